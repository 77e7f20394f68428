# Catch2 unit and closed-loop tests (added per block).
