#include "input/Lexer.h"

#include "core/Error.h"

#include <cstdio>

namespace granula {

int count_triple_quotes(const std::string& s) {
    int n = 0;
    for (std::size_t pos = s.find("\"\"\""); pos != std::string::npos;
         pos = s.find("\"\"\"", pos + 3))
        ++n;
    return n;
}

std::optional<LogicalLine> LineReader::next() {
    std::string line;
    bool any = false;
    LogicalLine out;
    for (;;) {
        std::string physical;
        if (!std::getline(*in_, physical)) {
            if (!any) return std::nullopt;
            // End of file inside a continuation: use what was read (LAMMPS does the same).
            std::size_t m = line.size();
            while (m > 0 && is_blank(line[m - 1])) --m;
            line.resize(m);
            break;
        }
        if (!any) out.first_line = line_ + 1;
        any = true;
        ++line_;
        line += physical;
        if (!in_->eof()) line += '\n';
        // m = index one past the last non-blank character
        std::size_t m = line.size();
        while (m > 0 && is_blank(line[m - 1])) --m;
        if (m == 0 || line[m - 1] != '&') {
            if (count_triple_quotes(line) % 2 == 1) {
                // inside a triple-quoted string: keep one character after the text (the newline,
                // or a blank when the line had trailing blanks) and read on
                line.resize(std::min(line.size(), m + 1));
                if (in_->eof()) break;
                continue;
            }
            line.resize(m);
            break;
        }
        line.resize(m - 1); // drop the '&': the next line is appended right here
        if (in_->eof()) break;
    }
    out.text = std::move(line);
    return out;
}

bool LineReader::rewind() {
    in_->clear();
    in_->seekg(0);
    if (!*in_) {
        in_->clear();
        return false;
    }
    line_ = 0;
    return true;
}

std::size_t QuoteTracker::step(const std::string& s, std::size_t i) {
    const bool triple = s.compare(i, 3, "\"\"\"") == 0;
    if (state_ == 0) {
        if (triple) {
            state_ = 3;
            return 3;
        }
        if (s[i] == '"')
            state_ = 2;
        else if (s[i] == '\'')
            state_ = 1;
    } else {
        if (state_ == 3 && triple) {
            state_ = 0;
            return 3;
        }
        if (state_ == 2 && s[i] == '"')
            state_ = 0;
        else if (state_ == 1 && s[i] == '\'')
            state_ = 0;
    }
    return 1;
}

std::string strip_comment(const std::string& line) {
    QuoteTracker quotes;
    for (std::size_t i = 0; i < line.size();) {
        if (line[i] == '#' && !quotes.inside()) return line.substr(0, i);
        i += quotes.step(line, i);
    }
    return line;
}

std::vector<std::string> split_words(const std::string& line) {
    std::vector<std::string> words;
    std::size_t i = 0;
    const std::size_t n = line.size();
    for (;;) {
        while (i < n && is_blank(line[i])) ++i;
        if (i >= n) break;
        if (line.compare(i, 3, "\"\"\"") == 0) {
            std::size_t stop = line.find("\"\"\"", i + 3);
            if (stop == std::string::npos)
                throw InputError("Unbalanced quotes in input line: no closing \"\"\"");
            words.push_back(line.substr(i + 3, stop - i - 3));
            i = stop + 3;
            if (i < n && !is_blank(line[i]))
                throw InputError("Input line quote not followed by white-space: '" +
                                 line.substr(i) + "' right after \"\"\"" + words.back() + "\"\"\"");
        } else if (line[i] == '"' || line[i] == '\'') {
            const char q = line[i];
            std::size_t stop = line.find(q, i + 1);
            if (stop == std::string::npos)
                throw InputError(std::string("Unbalanced quotes in input line: no closing ") + q +
                                 " for " + line.substr(i));
            words.push_back(line.substr(i + 1, stop - i - 1));
            i = stop + 1;
            if (i < n && !is_blank(line[i]))
                throw InputError("Input line quote not followed by white-space: '" +
                                 line.substr(i) + "' right after " + q + words.back() + q);
        } else {
            std::size_t stop = i;
            while (stop < n && !is_blank(line[stop])) ++stop;
            words.push_back(line.substr(i, stop - i));
            i = stop;
        }
    }
    return words;
}

std::string printable(const std::string& text) {
    std::string out;
    out.reserve(text.size());
    for (unsigned char c : text) {
        if (c == '\n')
            out += "\\n";
        else if (c == '\t')
            out += "\\t";
        else if (c == '\r')
            out += "\\r";
        else if (c < 0x20 || c == 0x7f) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\x%02x", c);
            out += buf;
        } else
            out += static_cast<char>(c);
    }
    return out;
}

} // namespace granula
