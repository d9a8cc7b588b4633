#pragma once
// The lexical rules of a LAMMPS input deck (as LAMMPS 29Sep2021 applies them):
//  - a line ending in '&' (trailing white space allowed) continues on the next line; the '&' and
//    what follows it are dropped, so "a &\nb" reads "a b" and "a&\nb" reads "ab";
//  - a line with an odd number of """ continues on the next line, keeping the newline (or one
//    blank, if the line had trailing blanks);
//  - '#' starts a comment unless it is inside single, double or triple quotes;
//  - words are separated by white space; a word starting with ', " or """ runs to the matching
//    quote, which must be followed by white space or the end of the line. Quotes elsewhere in a
//    word are ordinary characters.
#include <istream>
#include <optional>
#include <string>
#include <vector>

namespace granula {

/// One command line as read from a deck, continuation lines joined.
struct LogicalLine {
    std::string text;
    long first_line = 0; ///< 1-based number of its first physical line
};

/// Reads logical lines from a stream, counting physical lines.
class LineReader {
public:
    explicit LineReader(std::istream& in) : in_(&in) {}
    /// The next logical line, or nullopt at the end of the stream.
    std::optional<LogicalLine> next();
    /// Starts again from the top of the stream (jump SELF); false when the stream cannot seek.
    bool rewind();
    void reset(std::istream& in) {
        in_ = &in;
        line_ = 0;
    }
    long line() const { return line_; }

private:
    std::istream* in_;
    long line_ = 0;
};

/// Number of non-overlapping """ in a string.
int count_triple_quotes(const std::string& s);

/// Quote state while scanning a line left to right (0 none, 1 ', 2 ", 3 """).
class QuoteTracker {
public:
    /// Looks at position i of s; returns how many characters the caller should copy/skip as a
    /// unit (3 for a triple quote, else 1) and updates the state.
    std::size_t step(const std::string& s, std::size_t i);
    bool inside() const { return state_ != 0; }

private:
    int state_ = 0;
};

/// Removes a '#' comment that is not inside quotes.
std::string strip_comment(const std::string& line);

/// Splits a line into words, removing the enclosing quotes of quoted words. Throws InputError
/// for an unbalanced quote or a closing quote not followed by white space.
std::vector<std::string> split_words(const std::string& line);

/// True for the characters LAMMPS treats as white space between words (" \t\n\v\f\r").
inline bool is_blank(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r';
}

/// Escapes control characters (newlines, NUL, ...) so that a message stays on one line.
std::string printable(const std::string& text);

} // namespace granula
