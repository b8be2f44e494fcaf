#pragma once
// Whitespace-separated text files (CARMEN logs, "t x y theta" trajectories, relation files): the
// tokenizer and line walker they share, and how a bad token is quoted in an error.

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace ctxmap::io {

std::vector<std::string_view> split_whitespace(std::string_view line);

// The token in quotes, cut at 40 characters with non-printable bytes escaped, so a corrupted
// (possibly binary) file cannot flood the terminal with one error message.
std::string quoted_token(std::string_view text);

// Calls visit(line_number, tokens) for each line with tokens, after stripping '#' comments.
void for_each_token_line(
    const std::string& text,
    const std::function<void(int, const std::vector<std::string_view>&)>& visit);

}  // namespace ctxmap::io
