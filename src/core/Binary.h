#pragma once
// Little binary serialisation for restart files: values and vectors of trivially copyable types
// appended to a byte buffer, read back with bounds checks (a truncated or corrupt buffer raises
// InputError, never reads past the end).
#include "core/Error.h"

#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace granula {

class BinaryWriter {
public:
    void bytes(const void* data, std::size_t n) {
        const auto* p = static_cast<const char*>(data);
        buffer_.insert(buffer_.end(), p, p + n);
    }
    template <class T> void value(const T& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        bytes(&v, sizeof(T));
    }
    template <class T> void vector(const std::vector<T>& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        value<std::uint64_t>(v.size());
        if (!v.empty()) bytes(v.data(), v.size() * sizeof(T));
    }
    void string(const std::string& s) {
        value<std::uint64_t>(s.size());
        bytes(s.data(), s.size());
    }
    const std::vector<char>& buffer() const { return buffer_; }

private:
    std::vector<char> buffer_;
};

class BinaryReader {
public:
    BinaryReader(const char* data, std::size_t size) : data_(data), size_(size) {}
    void bytes(void* out, std::size_t n) {
        if (n > size_ - pos_) throw InputError("restart data is truncated");
        std::memcpy(out, data_ + pos_, n);
        pos_ += n;
    }
    template <class T> T value() {
        static_assert(std::is_trivially_copyable_v<T>);
        T v;
        bytes(&v, sizeof(T));
        return v;
    }
    template <class T> void value(T& v) { v = value<T>(); }
    /// A count of `what` (items of at least `min_bytes` each, all still to be read), refused
    /// before anything is allocated when the rest of the data cannot hold that many: an edited
    /// count must not become a huge allocation, nor a loop reading past the end.
    std::uint64_t count(std::size_t min_bytes, const char* what) {
        const auto n = value<std::uint64_t>();
        const std::size_t left = size_ - pos_;
        if (min_bytes > 0 && n > left / min_bytes)
            throw InputError("the count of " + std::string(what) + " is " + std::to_string(n) +
                             ", too large: the " + std::to_string(left) +
                             " bytes of state left hold at most " +
                             std::to_string(left / min_bytes) + " (an edited or corrupt file)");
        return n;
    }
    template <class T> void vector(std::vector<T>& v, const char* what = "array elements") {
        const auto n = count(sizeof(T), what);
        v.resize(n);
        if (n) bytes(v.data(), n * sizeof(T));
    }
    std::string string() {
        const auto n = count(1, "characters of a string");
        std::string s(data_ + pos_, n);
        pos_ += n;
        return s;
    }
    bool done() const { return pos_ == size_; }

private:
    const char* data_;
    std::size_t size_, pos_ = 0;
};

} // namespace granula
