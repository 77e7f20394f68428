// The one Catch2 main of every test executable (kept in its own translation unit so that the
// test files compile fast and only this file pays for Catch2's runner).
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
