// read_data FILE: builds the box, the shapes and the grains from a text data file (the format of
// write_data, doc/commands/write_data.md) into an empty scene, so that samples made elsewhere can
// be loaded. Masses and moments come from each grain's shape, size and density, as create_grains
// makes them. Errors name the file, the line and the offending word; nothing is loaded then.
#include "api/Command.h"
#include "input/Interpreter.h"
#include "run/Simulation.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace granula {
namespace {

struct DataLine {
    int number = 0;
    Args words;
};

struct DataShape {
    std::string name, kind;
    double alpha = 0.0;
    std::vector<Vec2> points;
    std::vector<double> radii;
};

struct DataGrain {
    int tag = 0, shape = 0;
    double size = 0, density = 0, theta = 0, mu = -1;
    Vec2 x, v;
    double omega = 0;
};

void read_data_command(Interpreter& in, const Args& args) {
    require_args(args, 1, "read_data FILE");
    if (args.size() > 1)
        throw InputError("Illegal read_data command: unexpected '" + args[1] +
                         "' (read_data FILE)");
    Simulation& sim = in.sim();
    if (sim.box.defined || sim.grains.count() > 0 || sim.shapes.count() > 0)
        throw InputError("read_data needs an empty scene: it must come before create_box, shape "
                         "and create_grains (or after 'clear')");
    const std::string& path = args[0];
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw InputError("Cannot read data file '" + path + "': it is a directory");
    std::ifstream file(path);
    if (!file) throw InputError("Cannot open data file '" + path + "': " + std::strerror(errno));

    std::vector<DataLine> lines;
    std::string text;
    for (int number = 1; std::getline(file, text); ++number) {
        const auto hash = text.find('#');
        if (hash != std::string::npos) text.erase(hash);
        std::istringstream words(text);
        DataLine line{number, {}};
        for (std::string w; words >> w;) line.words.push_back(w);
        if (!line.words.empty()) lines.push_back(std::move(line));
    }
    std::size_t at = 0;
    const DataLine* current = nullptr;
    auto fail = [&](const std::string& message) -> InputError {
        return InputError(fmt::format("Data file '{}' line {}: {}", path,
                                      current ? current->number : 0, message));
    };
    auto number = [&](const std::string& word, const char* what) {
        try {
            return parse_double(word, what);
        } catch (const InputError& e) {
            throw fail(e.what());
        }
    };
    auto integer = [&](const std::string& word, const char* what) {
        try {
            return parse_int(word, what);
        } catch (const InputError& e) {
            throw fail(e.what());
        }
    };
    auto is_section = [](const Args& w) {
        return w.size() == 1 && (w[0] == "Shapes" || w[0] == "Grains" || w[0] == "Velocities");
    };

    long long ngrains = -1, nshapes = -1;
    double lo[2] = {0, 0}, hi[2] = {0, 0};
    bool has_axis[2] = {false, false};
    bool walls[4] = {true, true, true, true};
    for (; at < lines.size() && !is_section(lines[at].words); ++at) {
        current = &lines[at];
        const Args& w = current->words;
        if (w.size() == 2 && w[1] == "grains")
            ngrains = integer(w[0], "number of grains");
        else if (w.size() == 2 && w[1] == "shapes")
            nshapes = integer(w[0], "number of shapes");
        else if (w[0] != "walls" && w.size() == 4 &&
                 ((w[2] == "xlo" && w[3] == "xhi") || (w[2] == "ylo" && w[3] == "yhi"))) {
            const int axis = w[2] == "xlo" ? 0 : 1;
            lo[axis] = number(w[0], w[2].c_str());
            hi[axis] = number(w[1], w[3].c_str());
            if (!(hi[axis] > lo[axis])) throw fail("the box is empty along " + w[2] + " " + w[3]);
            has_axis[axis] = true;
        } else if (w[0] == "walls") {
            for (bool& b : walls) b = false;
            for (std::size_t k = 1; k < w.size(); ++k) {
                if (w[k] == "none" && w.size() == 2) break;
                const int side = Box::side_from_name(w[k]);
                if (side < 0)
                    throw fail("unknown wall '" + w[k] +
                               "'. Valid walls are: xlo xhi ylo yhi none");
                walls[side] = true;
            }
        } else {
            throw fail("unknown header line starting with '" + w[0] +
                       "'. Valid header lines are: N grains, N shapes, A B xlo xhi, A B ylo yhi, "
                       "walls ...; then the sections Shapes, Grains, Velocities");
        }
    }
    if (ngrains < 0 || nshapes < 0 || !has_axis[0] || !has_axis[1])
        throw InputError("Data file '" + path +
                         "': the header needs 'N grains', 'N shapes', 'A B xlo xhi' and "
                         "'A B ylo yhi'");

    std::vector<DataShape> shapes;
    std::vector<DataGrain> grains;
    bool has_velocities = false;
    while (at < lines.size()) {
        current = &lines[at];
        if (!is_section(current->words))
            throw fail("expected a section (Shapes, Grains, Velocities), found '" +
                       current->words[0] + "'");
        const std::string section = current->words[0];
        ++at;
        auto row = [&](std::size_t words) -> const Args& {
            if (at >= lines.size()) throw fail("the " + section + " section ends too early");
            current = &lines[at++];
            if (current->words.size() != words)
                throw fail(fmt::format("expected {} numbers in section {}, found {} words", words,
                                       section, current->words.size()));
            return current->words;
        };
        if (section == "Shapes") {
            if (!shapes.empty()) throw fail("a second Shapes section");
            for (long long s = 0; s < nshapes; ++s) {
                const Args& w = row(5);
                if (integer(w[0], "shape id") != s + 1)
                    throw fail(fmt::format("shape ids must run 1..{} in order", nshapes));
                DataShape shape{w[1], w[2], number(w[3], "alpha"), {}, {}};
                if (shape.kind != "disc" && shape.kind != "clump" && shape.kind != "polygon")
                    throw fail("unknown shape kind '" + shape.kind +
                               "'. Valid kinds are: disc clump polygon");
                const long long count = integer(w[4], "member or vertex count");
                if (count < 1 || count > 1000000) throw fail("impossible member or vertex count");
                for (long long k = 0; k < count; ++k) {
                    const Args& p = row(shape.kind == "polygon" ? 2 : 3);
                    shape.points.push_back({number(p[0], "x"), number(p[1], "y")});
                    if (shape.kind != "polygon") shape.radii.push_back(number(p[2], "radius"));
                }
                shapes.push_back(std::move(shape));
            }
        } else if (section == "Grains") {
            if (!grains.empty()) throw fail("a second Grains section");
            std::set<long long> tags;
            for (long long i = 0; i < ngrains; ++i) {
                const Args& w = row(8);
                DataGrain g;
                const long long tag = integer(w[0], "tag");
                if (tag < 1 || tag > 2147483647) throw fail("tag '" + w[0] + "' out of range");
                if (!tags.insert(tag).second) throw fail("tag " + w[0] + " appears twice");
                g.tag = static_cast<int>(tag);
                const long long shape = integer(w[1], "shape id");
                if (shape < 1 || shape > nshapes)
                    throw fail(fmt::format("shape id '{}' is not one of 1..{}", w[1], nshapes));
                g.shape = static_cast<int>(shape - 1);
                g.size = number(w[2], "size");
                g.density = number(w[3], "density");
                if (!(g.size > 0) || !(g.density > 0))
                    throw fail("size and density must be positive");
                g.x = {number(w[4], "x"), number(w[5], "y")};
                g.theta = number(w[6], "theta");
                g.mu = number(w[7], "mu");
                grains.push_back(g);
            }
        } else {
            if (grains.empty() && ngrains > 0) throw fail("Velocities must follow Grains");
            if (has_velocities) throw fail("a second Velocities section");
            has_velocities = true;
            std::map<int, std::size_t> row_of;
            for (std::size_t i = 0; i < grains.size(); ++i) row_of[grains[i].tag] = i;
            for (long long i = 0; i < ngrains; ++i) {
                const Args& w = row(4);
                const long long tag = integer(w[0], "tag");
                auto it = row_of.find(static_cast<int>(tag));
                if (it == row_of.end()) throw fail("velocity for unknown tag '" + w[0] + "'");
                DataGrain& g = grains[it->second];
                g.v = {number(w[1], "vx"), number(w[2], "vy")};
                g.omega = number(w[3], "omega");
            }
        }
    }
    current = nullptr;
    if (static_cast<long long>(shapes.size()) != nshapes)
        throw InputError("Data file '" + path + "': the Shapes section is missing");
    if (static_cast<long long>(grains.size()) != ngrains)
        throw InputError("Data file '" + path + "': the Grains section is missing");

    // Everything parsed: build the shapes in a scratch table first (a shape may be invalid),
    // then commit.
    Shapes table;
    for (const DataShape& s : shapes) {
        try {
            if (table.find(s.name) >= 0) throw InputError("shape name '" + s.name + "' twice");
            if (s.kind == "disc") {
                if (s.points.size() != 1)
                    throw InputError("a disc shape has one member (grains set the size)");
                table.add_disc(s.name);
            } else if (s.kind == "clump") {
                table.add_clump(s.name, s.points, s.radii, s.alpha);
            } else {
                table.add_polygon(s.name, s.points, s.alpha);
            }
        } catch (const InputError& e) {
            throw InputError("Data file '" + path + "' shape '" + s.name + "': " + e.what());
        }
    }
    sim.shapes = table;
    Box& box = sim.box;
    box.wall[xlo].position = lo[0];
    box.wall[xhi].position = hi[0];
    box.wall[ylo].position = lo[1];
    box.wall[yhi].position = hi[1];
    for (int s = 0; s < 4; ++s) box.wall[s].exists = walls[s];
    box.defined = true;
    for (const DataGrain& d : grains) {
        const ShapeInfo& s = sim.shapes[d.shape];
        const double m = d.density * s.area * d.size * d.size;
        const double inertia = d.density * s.polar_moment * d.size * d.size * d.size * d.size;
        const std::size_t i =
            sim.grains.add(d.x, d.theta, d.shape, d.size, d.density, m, inertia, d.tag);
        sim.grains.v[i] = d.v;
        sim.grains.omega[i] = d.omega;
        sim.grains.mu[i] = d.mu;
    }
    sim.neighbors.invalidate();
    in.output().both(fmt::format("Read data file {}: {} grains, {} shapes\n", path, grains.size(),
                                 shapes.size()));
}
} // namespace
} // namespace granula

GRANULA_COMMAND("read_data", granula::read_data_command);
