// The registration contract (doc/architecture.md): every file under styles/ registers what it
// defines from its own file, every registered style and command has its doc page, and an
// unknown name is refused with the list of valid ones.
#include "api/Command.h"
#include "api/Style.h"
#include "core/Error.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

namespace granula {
namespace {

namespace fs = std::filesystem;

/// Source files (absolute, as CMake globbed them) that registered at least one name.
std::set<std::string> registering_files() {
    std::set<std::string> files;
    auto collect = [&](const auto& registry) {
        for (const auto& [name, entry] : registry.entries())
            files.insert(fs::weakly_canonical(entry.file).string());
    };
    collect(PairRegistry::instance());
    collect(FixRegistry::instance());
    collect(ComputeRegistry::instance());
    collect(DumpRegistry::instance());
    collect(CommandRegistry::instance());
    return files;
}

TEST(Registry, EveryStyleFileRegistersWhatItDefines) {
    std::ifstream list(std::string(GRANULA_BINARY_DIR) + "/style_files.txt");
    ASSERT_TRUE(list) << "style_files.txt is written by CMake";
    const auto registered = registering_files();
    int files = 0;
    for (std::string line; std::getline(list, line);) {
        if (line.empty()) continue;
        ++files;
        const fs::path file = fs::weakly_canonical(line);
        // A file that registers nothing is a shared base (its header of the same name says so).
        if (registered.count(file.string()) == 0) {
            EXPECT_TRUE(fs::exists(fs::path(file).replace_extension(".h")))
                << file << " registers no name and is not a shared base with a header";
        }
    }
    EXPECT_GT(files, 20);
}

TEST(Registry, EveryRegisteredNameHasItsDocPage) {
    const fs::path doc = fs::path(GRANULA_SOURCE_DIR) / "doc";
    auto style_pages = [&](const auto& registry, const char* family) {
        for (const auto& [name, entry] : registry.entries()) {
            const fs::path page =
                doc / "styles" / family / (fs::path(entry.file).stem().string() + ".md");
            EXPECT_TRUE(fs::exists(page)) << family << " style '" << name << "' has no " << page;
        }
    };
    style_pages(PairRegistry::instance(), "pair");
    style_pages(FixRegistry::instance(), "fix");
    style_pages(ComputeRegistry::instance(), "compute");
    style_pages(DumpRegistry::instance(), "dump");
    for (const auto& [name, entry] : CommandRegistry::instance().entries()) {
        const fs::path page = doc / "commands" / (name + ".md");
        EXPECT_TRUE(fs::exists(page)) << "command '" << name << "' has no " << page;
    }
}

TEST(Registry, UnknownNameListsTheValidOnes) {
    try {
        PairRegistry::instance().get("clmp", "pair style");
        FAIL() << "an unknown pair style was accepted";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("Unknown pair style 'clmp'"), std::string::npos) << what;
        EXPECT_NE(what.find("clump"), std::string::npos) << what;
    }
}

} // namespace
} // namespace granula
