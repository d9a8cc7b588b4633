#include "output/PvdCollection.h"

#include "output/AtomicFile.h"

#include <algorithm>
#include <fmt/format.h>

namespace granula {

namespace {
/// The five XML special characters in an attribute value.
std::string xml_escape(const std::string& s) {
    std::string out;
    out.reserve(s.size());
    for (char c : s) {
        switch (c) {
        case '&':
            out += "&amp;";
            break;
        case '<':
            out += "&lt;";
            break;
        case '>':
            out += "&gt;";
            break;
        case '"':
            out += "&quot;";
            break;
        case '\'':
            out += "&apos;";
            break;
        default:
            out += c;
        }
    }
    return out;
}
} // namespace

void PvdCollection::add(long long step, double time, const std::filesystem::path& file) {
    const auto base =
        path_.parent_path().empty() ? std::filesystem::path(".") : path_.parent_path();
    std::filesystem::path rel = file.lexically_proximate(base);
    if (rel.empty()) rel = file;
    Entry e{step, time, rel.generic_string()};
    auto it = std::find_if(entries_.begin(), entries_.end(),
                           [&](const Entry& x) { return x.step == step; });
    if (it != entries_.end())
        *it = std::move(e);
    else
        entries_.push_back(std::move(e));
    write_file_atomically(path_, text(), durability);
}

std::string PvdCollection::text() const {
    std::string s = "<?xml version=\"1.0\"?>\n"
                    "<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\" "
                    "header_type=\"UInt64\">\n  <Collection>\n";
    for (const Entry& e : entries_)
        s += fmt::format("    <DataSet timestep=\"{:.17g}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
                         e.time, xml_escape(e.file));
    s += "  </Collection>\n</VTKFile>\n";
    return s;
}

} // namespace granula
