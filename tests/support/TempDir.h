#pragma once
// A scratch directory for one test, removed at its end: named after the process, the running
// test and an optional tag, so parallel ctest processes and tests never share one.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <unistd.h>

namespace granula::test {

struct TempDir {
    std::filesystem::path path;

    explicit TempDir(const std::string& tag = "") {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        std::string name = "granula-" + std::to_string(::getpid());
        if (info) name += std::string("-") + info->test_suite_name() + "-" + info->name();
        if (!tag.empty()) name += "-" + tag;
        for (char& c : name)
            if (c == '/') c = '_'; // parameterised test names
        path = std::filesystem::temp_directory_path() / name;
        std::filesystem::remove_all(path);
        std::filesystem::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;

    std::string file(const std::string& name) const { return (path / name).string(); }
    std::string operator/(const std::string& name) const { return file(name); }
};

} // namespace granula::test
