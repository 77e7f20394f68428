#pragma once
// toml++ builds a dotted key (a.b.c = 1, [a.b.c]) by recursion, one stack frame per part: a key of
// 50 000 parts overflows the stack before the parser can say anything. Nested arrays and inline
// tables it limits itself (TOML_MAX_NESTED_VALUES). This scan runs first and refuses such keys.
#include <cstddef>
#include <string_view>

namespace sftc::sil {

/// Keys of scenario and campaign files have at most three parts; anything past this is refused.
inline constexpr std::size_t kMaxTomlKeyParts = 64;

struct TomlKeyDepth {
  std::size_t line = 0;    ///< 1-based line of the first key with more than the limit's parts
  std::size_t column = 0;  ///< 1-based column where that key starts
  std::size_t parts = 0;   ///< its parts (0: every key is within the limit)
};

/// The first key (in a key/value pair or a [table] header, at any nesting) with more than
/// `max_parts` dot-separated parts, outside strings and comments.
TomlKeyDepth find_deep_toml_key(std::string_view text, std::size_t max_parts);

}  // namespace sftc::sil
