#pragma once
// The characters of a `say` message. The say effector takes printable ASCII without space and
// parentheses, but rcssserver3d's S-expression parser reads the message as one atom first and keeps
// only '!', '#'-'&' and '*'-'~' there: a '"' or a '\'' starts a string or a quote, a '\\' escapes the
// next character, and a ';' at the start is a comment; such a message arrives cut or empty.

namespace nomo {

constexpr bool IsSayChar(char c) { return c == '!' || (c >= '#' && c <= '&') || (c >= '*' && c <= '~' && c != '\\'); }

}  // namespace nomo
