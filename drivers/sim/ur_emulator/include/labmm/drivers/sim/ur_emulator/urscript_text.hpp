#pragma once
// How URScript text is read line by line, shared by the script reader (ScriptAssembler) and the
// syntax check: comments, parentheses outside string literals, and the line endings that make a
// statement go on to the next line.
#include <string_view>

namespace labmm::drivers::sim {

// Without leading and trailing blanks (space, tab, CR).
std::string_view trim(std::string_view s);
// True if s starts with the word w followed by a blank.
bool starts_with_word(std::string_view s, std::string_view w);
// The line without a trailing '#' comment that is not inside a string literal.
std::string_view code_part(std::string_view s);
// Parentheses and brackets opened minus closed, outside string literals.
int paren_balance(std::string_view code);
// True if the line ends in a binary operator, a comma or `not`: the expression goes on.
bool ends_in_operator(std::string_view code);

}  // namespace labmm::drivers::sim
