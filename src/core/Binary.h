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
    template <class T> void vector(std::vector<T>& v) {
        const auto n = value<std::uint64_t>();
        if (n > (size_ - pos_) / sizeof(T)) throw InputError("restart data is truncated");
        v.resize(n);
        if (n) bytes(v.data(), n * sizeof(T));
    }
    std::string string() {
        const auto n = value<std::uint64_t>();
        if (n > size_ - pos_) throw InputError("restart data is truncated");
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
