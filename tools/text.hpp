// Small text helpers shared by the tools' file parsers.
#ifndef GENTRACK_TOOLS_TEXT_HPP
#define GENTRACK_TOOLS_TEXT_HPP

#include <cstddef>
#include <string>
#include <string_view>

namespace gtk {

// Without surrounding blanks and a trailing '\r' (CRLF files).
inline std::string_view trim(std::string_view s)
{
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t'))
        s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
        s.remove_suffix(1);
    return s;
}

// A field quoted for an error message, shortened so one bad line cannot
// flood the terminal.
inline std::string quote(std::string_view s, std::size_t max = 40)
{
    if (s.size() > max)
        return "'" + std::string(s.substr(0, max)) + "...'";
    return "'" + std::string(s) + "'";
}

} // namespace gtk

#endif
