#include "restart/Restart.h"

#include "core/Binary.h"
#include "core/Error.h"
#include "grains/FiniteState.h"
#include "output/AtomicFile.h"
#include "run/Simulation.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <iterator>
#include <sstream>
#include <zlib.h>

namespace granula::restart {

namespace {

constexpr char magic[8] = {'\x89', 'G', 'R', 'N', 'R', 'S', 'T', '\n'};
constexpr std::size_t header_bytes = 44;
constexpr const char* payload_tag = "granula restart payload";

std::uint32_t crc32_of(const char* data, std::size_t n) {
    uLong crc = crc32(0L, Z_NULL, 0);
    // zlib takes uInt lengths: feed large buffers in pieces.
    while (n > 0) {
        const uInt piece = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
        crc = crc32(crc, reinterpret_cast<const Bytef*>(data), piece);
        data += piece;
        n -= piece;
    }
    return static_cast<std::uint32_t>(crc);
}

// --- writing ---------------------------------------------------------------------------------
// Structs with padding are written field by field: padding bytes are indeterminate and would
// make two files of the same state (and the fingerprint) differ.

void write_args(BinaryWriter& w, const Args& args) {
    w.value<std::uint64_t>(args.size());
    for (const auto& a : args) w.string(a);
}

template <class Style> std::vector<char> state_of(const Style& style) {
    BinaryWriter w;
    style.write_state(w);
    return w.buffer();
}

void write_dynamics(const Simulation& sim, BinaryWriter& w) {
    w.string(payload_tag);
    w.value<std::int64_t>(sim.step);
    w.value(sim.time);
    w.value(sim.dt);
    w.value<std::int32_t>(sim.check_every);
    std::ostringstream rng;
    rng << sim.rng;
    w.string(rng.str());

    const Shapes& shapes = sim.shapes;
    w.value<std::uint64_t>(shapes.count());
    for (std::size_t s = 0; s < shapes.count(); ++s) {
        const ShapeInfo& info = shapes[s];
        w.string(info.name);
        w.value<std::uint8_t>(static_cast<std::uint8_t>(info.kind));
        w.value(info.alpha);
        w.value(info.area);
        w.value(info.polar_moment);
        w.value(info.bounding_radius);
        w.value(info.inradius);
        w.value<std::int32_t>(info.first);
        w.value<std::int32_t>(info.count);
    }
    w.vector(shapes.member_centre);
    w.vector(shapes.member_radius);
    w.vector(shapes.vertex);
    w.vector(shapes.edge_normal);
    w.vector(shapes.edge_length);

    const Grains& g = sim.grains;
    w.vector(g.x);
    w.vector(g.v);
    w.vector(g.theta);
    w.vector(g.omega);
    w.vector(g.f);
    w.vector(g.torque);
    w.vector(g.mass);
    w.vector(g.inertia);
    w.vector(g.shape);
    w.vector(g.size);
    w.vector(g.density);
    w.vector(g.tag);
    w.vector(g.mask);
    w.vector(g.mu);

    w.value<std::uint8_t>(sim.box.defined ? 1 : 0);
    for (const Wall& wall : sim.box.wall) {
        w.value(wall.position);
        w.value(wall.velocity);
        w.value(wall.force);
        w.value(wall.shear);
        w.value<std::int32_t>(wall.contacts);
        w.value(wall.stiffness_sum);
        w.value(wall.damping_sum);
        w.value<std::uint8_t>(wall.exists ? 1 : 0);
    }

    write_args(w, sim.groups.names());
    w.value<std::uint64_t>(sim.regions.size());
    for (const auto& [name, r] : sim.regions) {
        w.string(name);
        w.value(r.xlo);
        w.value(r.xhi);
        w.value(r.ylo);
        w.value(r.yhi);
    }

    const NeighborList& nl = sim.neighbors;
    w.value(nl.settings.skin);
    w.value<std::int32_t>(nl.settings.every);
    w.value<std::int32_t>(nl.settings.delay);
    w.value<std::uint8_t>(nl.settings.check ? 1 : 0);
    // The list itself: its pair numbering is what the pair styles' springs are filed under.
    w.vector(nl.first);
    w.vector(nl.partner);
    w.vector(nl.bounding_radius);
    w.value<std::int64_t>(nl.builds);
    w.value<std::int64_t>(nl.last_build_step);

    w.value<std::uint8_t>(sim.pair ? 1 : 0);
    if (sim.pair) {
        w.string(sim.pair->style_name);
        write_args(w, sim.pair->style_args);
        w.value<std::uint64_t>(sim.pair->coeff_lines.size());
        for (const auto& line : sim.pair->coeff_lines) write_args(w, line);
        w.vector(state_of(*sim.pair));
    }

    w.value<std::uint64_t>(sim.fixes.size());
    for (const auto& f : sim.fixes) {
        w.string(f->id());
        w.string(f->group());
        w.string(f->style_name);
        write_args(w, f->style_args);
        w.value<std::int32_t>(f->nevery);
        w.vector(state_of(*f));
    }
}

void write_outputs(const Simulation& sim, BinaryWriter& w) {
    w.value<std::uint64_t>(sim.computes.size());
    for (const auto& c : sim.computes) {
        w.string(c->id());
        w.string(c->group());
        w.string(c->style_name);
        write_args(w, c->style_args);
        w.vector(state_of(*c));
    }
    const ContactTable& t = sim.contacts;
    w.value<std::uint8_t>(t.record ? 1 : 0);
    w.value<std::int64_t>(t.step);
    w.value<std::uint64_t>(t.points.size());
    for (const ContactPoint& p : t.points) {
        w.value<std::int32_t>(p.i);
        w.value<std::int32_t>(p.j);
        w.value(p.feature);
        w.value(p.x);
        w.value(p.n);
        w.value(p.overlap);
        w.value(p.fn);
        w.value(p.ft);
        w.value<std::uint8_t>(static_cast<std::uint8_t>(p.type));
        w.value(p.points_in_pair);
        w.value<std::uint8_t>(p.sliding ? 1 : 0);
    }
}

template <class T> void put(std::vector<char>& out, T v) {
    const auto* p = reinterpret_cast<const char*>(&v);
    out.insert(out.end(), p, p + sizeof(T));
}
template <class T> T get(const char* p) {
    T v;
    std::memcpy(&v, p, sizeof(T));
    return v;
}

// --- reading ---------------------------------------------------------------------------------

Args read_args(BinaryReader& r) {
    const auto n = r.count(8, "arguments of a command"); // each one a string
    Args args;
    for (std::uint64_t k = 0; k < n; ++k) args.push_back(r.string());
    return args;
}

template <class Style>
void load_state(Style& style, const std::vector<char>& blob, const std::string& what) {
    BinaryReader r(blob.data(), blob.size());
    style.read_state(r);
    if (!r.done())
        throw InputError(what + " did not read all of its saved state (was the file written by "
                                "another build of this style?)");
}

template <class T> void check_size(const std::vector<T>& v, std::size_t n, const char* what) {
    if (v.size() != n)
        throw InputError(fmt::format("{} has {} rows for {} grains", what, v.size(), n));
}

/// Fills `sim` (holding no scene) from the payload; throws on any inconsistency.
void load_payload(Simulation& sim, const char* data, std::size_t size) {
    BinaryReader r(data, size);
    if (r.string() != payload_tag) throw InputError("the payload does not start with its tag");
    sim.step = r.value<std::int64_t>();
    sim.time = r.value<double>();
    sim.dt = r.value<double>();
    sim.check_every = r.value<std::int32_t>();
    {
        std::istringstream rng(r.string());
        rng >> sim.rng;
        if (!rng) throw InputError("the random generator state does not parse");
    }

    Shapes& shapes = sim.shapes;
    // a shape: its name (8 bytes at least), kind, five doubles and two ints
    const auto nshapes = r.count(8 + 1 + 5 * 8 + 2 * 4, "shapes");
    std::vector<ShapeInfo> infos;
    for (std::uint64_t s = 0; s < nshapes; ++s) {
        ShapeInfo info;
        info.name = r.string();
        const auto kind = r.value<std::uint8_t>();
        if (kind > static_cast<std::uint8_t>(ShapeKind::polygon))
            throw InputError(fmt::format("shape '{}' has an unknown kind {}", info.name, kind));
        info.kind = static_cast<ShapeKind>(kind);
        r.value(info.alpha);
        r.value(info.area);
        r.value(info.polar_moment);
        r.value(info.bounding_radius);
        r.value(info.inradius);
        info.first = r.value<std::int32_t>();
        info.count = r.value<std::int32_t>();
        infos.push_back(std::move(info));
    }
    // The table's rows are made through its public API, then overwritten with the saved values:
    // recomputing areas and centroids would round differently and break bit-identity.
    for (const ShapeInfo& info : infos) {
        const int row = shapes.add_disc(info.name);
        shapes.at(static_cast<std::size_t>(row)) = info;
    }
    r.vector(shapes.member_centre);
    r.vector(shapes.member_radius);
    r.vector(shapes.vertex);
    r.vector(shapes.edge_normal);
    r.vector(shapes.edge_length);
    for (const ShapeInfo& info : infos) {
        const std::size_t end = static_cast<std::size_t>(info.first) + info.count;
        const std::size_t have =
            info.kind == ShapeKind::polygon ? shapes.vertex.size() : shapes.member_centre.size();
        if (info.first < 0 || info.count < 0 || end > have)
            throw InputError("shape '" + info.name + "' points outside the shape arrays");
    }

    Grains& g = sim.grains;
    r.vector(g.x, "grains");
    const std::size_t n = g.x.size();
    r.vector(g.v);
    r.vector(g.theta);
    r.vector(g.omega);
    r.vector(g.f);
    r.vector(g.torque);
    r.vector(g.mass);
    r.vector(g.inertia);
    r.vector(g.shape);
    r.vector(g.size);
    r.vector(g.density);
    r.vector(g.tag);
    r.vector(g.mask);
    r.vector(g.mu);
    check_size(g.v, n, "velocity");
    check_size(g.theta, n, "theta");
    check_size(g.omega, n, "omega");
    check_size(g.f, n, "force");
    check_size(g.torque, n, "torque");
    check_size(g.mass, n, "mass");
    check_size(g.inertia, n, "inertia");
    check_size(g.shape, n, "shape");
    check_size(g.size, n, "size");
    check_size(g.density, n, "density");
    check_size(g.tag, n, "tag");
    check_size(g.mask, n, "mask");
    check_size(g.mu, n, "mu");
    for (std::size_t i = 0; i < n; ++i)
        if (g.shape[i] < 0 || static_cast<std::size_t>(g.shape[i]) >= shapes.count())
            throw InputError(fmt::format("grain {} has shape row {} of {}", g.tag[i], g.shape[i],
                                         shapes.count()));

    sim.box.defined = r.value<std::uint8_t>() != 0;
    for (Wall& wall : sim.box.wall) {
        r.value(wall.position);
        r.value(wall.velocity);
        r.value(wall.force);
        r.value(wall.shear);
        wall.contacts = r.value<std::int32_t>();
        r.value(wall.stiffness_sum);
        r.value(wall.damping_sum);
        wall.exists = r.value<std::uint8_t>() != 0;
    }

    const Args groups = read_args(r);
    if (groups.empty() || groups[0] != "all" || groups.size() > 32)
        throw InputError("the group table is malformed");
    // Deleted groups leave holes that later `group` commands reuse: keep them as holes.
    Groups restored;
    for (std::size_t k = 1; k < groups.size(); ++k)
        restored.find_or_create(groups[k].empty() ? "\x01hole" + std::to_string(k) : groups[k]);
    for (std::size_t k = 1; k < groups.size(); ++k)
        if (groups[k].empty()) restored.remove("\x01hole" + std::to_string(k));
    sim.groups = restored;
    const auto nregions = r.count(8 + 4 * 8, "regions"); // a name and four doubles
    for (std::uint64_t k = 0; k < nregions; ++k) {
        const std::string name = r.string();
        Region region;
        r.value(region.xlo);
        r.value(region.xhi);
        r.value(region.ylo);
        r.value(region.yhi);
        sim.regions[name] = region;
    }

    NeighborList& nl = sim.neighbors;
    r.value(nl.settings.skin);
    nl.settings.every = r.value<std::int32_t>();
    nl.settings.delay = r.value<std::int32_t>();
    nl.settings.check = r.value<std::uint8_t>() != 0;
    r.vector(nl.first);
    r.vector(nl.partner);
    r.vector(nl.bounding_radius);
    nl.builds = r.value<std::int64_t>();
    nl.last_build_step = r.value<std::int64_t>();
    if (!nl.first.empty()) {
        check_size(nl.first, n + 1, "the neighbour list");
        for (std::size_t i = 0; i < n; ++i)
            if (nl.first[i] < 0 || nl.first[i] > nl.first[i + 1])
                throw InputError("the neighbour list is malformed");
        if (static_cast<std::size_t>(nl.first[n]) != nl.partner.size())
            throw InputError("the neighbour list is malformed");
        for (int j : nl.partner)
            if (j < 0 || static_cast<std::size_t>(j) >= n)
                throw InputError("the neighbour list names a grain that does not exist");
    }
    nl.invalidate(); // the private reference positions are not saved: rebuild at the next step

    if (r.value<std::uint8_t>() != 0) {
        const std::string style = r.string();
        const Args args = read_args(r);
        sim.pair = PairRegistry::instance().get(style, "pair style")(sim, args);
        sim.pair_style = style;
        const auto lines = r.count(8, "pair_coeff lines");
        for (std::uint64_t k = 0; k < lines; ++k) {
            const Args line = read_args(r);
            sim.pair->coeff(line);
            sim.pair->coeff_lines.push_back(line);
        }
        std::vector<char> blob;
        r.vector(blob);
        load_state(*sim.pair, blob, "pair_style " + style);
    }

    // Fixes are created after the computes (a fix may look one up), in deck order.
    struct SavedFix {
        std::string id, group, style;
        Args args;
        int nevery = 1;
        std::vector<char> blob;
    };
    std::vector<SavedFix> fixes;
    // a fix: id, group, style, arguments (8 bytes each at least), nevery, state
    const auto nfixes = r.count(4 * 8 + 4 + 8, "fixes");
    for (std::uint64_t k = 0; k < nfixes; ++k) {
        SavedFix f;
        f.id = r.string();
        f.group = r.string();
        f.style = r.string();
        f.args = read_args(r);
        f.nevery = r.value<std::int32_t>();
        r.vector(f.blob);
        fixes.push_back(std::move(f));
    }

    const auto ncomputes = r.count(4 * 8 + 8, "computes"); // as a fix, without nevery
    for (std::uint64_t k = 0; k < ncomputes; ++k) {
        const std::string id = r.string(), group = r.string(), style = r.string();
        const Args args = read_args(r);
        std::vector<char> blob;
        r.vector(blob);
        sim.groups.bit(group);
        auto c = ComputeRegistry::instance().get(style, "compute style")(sim, id, group, args);
        load_state(*c, blob, "compute " + id + " (" + style + ")");
        sim.add_compute(std::move(c));
    }
    for (const SavedFix& saved : fixes) {
        sim.groups.bit(saved.group);
        auto f = FixRegistry::instance().get(saved.style, "fix style")(sim, saved.id, saved.group,
                                                                       saved.args);
        f->nevery = saved.nevery;
        load_state(*f, saved.blob, "fix " + saved.id + " (" + saved.style + ")");
        sim.add_fix(std::move(f));
    }

    ContactTable& t = sim.contacts;
    t.record = r.value<std::uint8_t>() != 0;
    t.step = r.value<std::int64_t>();
    // a point: i, j, feature, x, n, overlap, fn, ft, type, points_in_pair, sliding
    const auto npoints = r.count(3 * 4 + 2 * 16 + 3 * 8 + 3, "contact points");
    t.points.resize(npoints);
    for (ContactPoint& p : t.points) {
        p.i = r.value<std::int32_t>();
        p.j = r.value<std::int32_t>();
        r.value(p.feature);
        r.value(p.x);
        r.value(p.n);
        r.value(p.overlap);
        r.value(p.fn);
        r.value(p.ft);
        const auto type = r.value<std::uint8_t>();
        if (type > static_cast<std::uint8_t>(ContactType::edge_edge))
            throw InputError("a contact point has an unknown type");
        p.type = static_cast<ContactType>(type);
        r.value(p.points_in_pair);
        p.sliding = r.value<std::uint8_t>() != 0;
        if (p.i < 0 || static_cast<std::size_t>(p.i) >= n || p.j < -4 || p.j >= static_cast<int>(n))
            throw InputError("a contact point names a grain that does not exist");
    }
    if (!r.done()) throw InputError("there are bytes after the end of the state");
}

} // namespace

std::vector<char> encode(const Simulation& sim) {
    // A style made without its registry (a test building one by hand) could not be recreated.
    if (sim.pair && sim.pair->style_name.empty())
        throw RunError("write_restart: the pair style was not made by pair_style");
    for (const auto& f : sim.fixes)
        if (f->style_name.empty())
            throw RunError("write_restart: fix '" + f->id() + "' was not made by the fix command");
    for (const auto& c : sim.computes)
        if (c->style_name.empty())
            throw RunError("write_restart: compute '" + c->id() +
                           "' was not made by the compute command");
    BinaryWriter w;
    write_dynamics(sim, w);
    write_outputs(sim, w);
    const std::vector<char>& payload = w.buffer();

    uLongf packed_size = compressBound(static_cast<uLong>(payload.size()));
    std::vector<char> packed(packed_size);
    // Level 1: restart files are written often (checkpoints, signals); DEM state compresses
    // poorly anyway (mantissas), so higher levels cost time for little.
    if (compress2(reinterpret_cast<Bytef*>(packed.data()), &packed_size,
                  reinterpret_cast<const Bytef*>(payload.data()),
                  static_cast<uLong>(payload.size()), 1) != Z_OK)
        throw RunError("write_restart: zlib could not compress the state");
    packed.resize(packed_size);

    std::vector<char> file(magic, magic + sizeof magic);
    put<std::uint32_t>(file, format_version);
    put<std::uint32_t>(file, 0u);
    put<std::uint64_t>(file, payload.size());
    put<std::uint64_t>(file, packed.size());
    put<std::uint32_t>(file, crc32_of(packed.data(), packed.size()));
    put<std::uint32_t>(file, crc32_of(payload.data(), payload.size()));
    put<std::uint32_t>(file, crc32_of(file.data(), file.size()));
    file.insert(file.end(), packed.begin(), packed.end());
    return file;
}

void write_file(const Simulation& sim, const std::string& path) {
    if (const std::string broken = non_finite_state(sim.box, sim.grains); !broken.empty())
        throw RunError(
            fmt::format("Cannot write restart file '{}' at step {}: {}", path, sim.step, broken));
    const std::vector<char> bytes = encode(sim);
    write_file_atomically(path, std::string_view(bytes.data(), bytes.size()));
}

void decode(Simulation& sim, const std::vector<char>& bytes, const std::string& name) {
    const std::string file = "Restart file '" + name + "'";
    const std::size_t size = bytes.size();
    const std::size_t head = std::min(size, sizeof magic);
    if (size == 0) throw InputError(file + " is empty: not a Granula restart file");
    if (std::memcmp(bytes.data(), magic, head) != 0)
        throw InputError(file + " is not a Granula restart file (its first bytes are not the "
                                "restart magic number)");
    if (size < header_bytes)
        throw InputError(fmt::format("{} is truncated: {} bytes, shorter than the {}-byte header",
                                     file, size, header_bytes));
    const char* h = bytes.data();
    if (get<std::uint32_t>(h + 40) != crc32_of(h, 40))
        throw InputError(file + " is corrupted: the header checksum does not match");
    const auto version = get<std::uint32_t>(h + 8);
    if (version != format_version)
        throw InputError(fmt::format("{} has format version {}; this build of Granula reads "
                                     "version {} only",
                                     file, version, format_version));
    const auto payload_size = get<std::uint64_t>(h + 16);
    const auto packed_size = get<std::uint64_t>(h + 24);
    if (size - header_bytes < packed_size)
        throw InputError(
            fmt::format("{} is truncated: {} of {} bytes", file, size, header_bytes + packed_size));
    if (size - header_bytes > packed_size)
        throw InputError(fmt::format("{} is corrupted: {} bytes after the end of its data", file,
                                     size - header_bytes - packed_size));
    const char* packed = h + header_bytes;
    if (crc32_of(packed, packed_size) != get<std::uint32_t>(h + 32))
        throw InputError(file + " is corrupted: the data checksum does not match");
    if (payload_size > (std::uint64_t{1} << 40))
        throw InputError(file + " is corrupted: an impossible state size");
    std::vector<char> payload(payload_size);
    uLongf out_size = static_cast<uLongf>(payload_size);
    if (uncompress(reinterpret_cast<Bytef*>(payload.data()), &out_size,
                   reinterpret_cast<const Bytef*>(packed),
                   static_cast<uLong>(packed_size)) != Z_OK ||
        out_size != payload_size)
        throw InputError(file + " is corrupted: its data does not decompress");
    if (crc32_of(payload.data(), payload.size()) != get<std::uint32_t>(h + 36))
        throw InputError(file + " is corrupted: the state checksum does not match");

    if (sim.box.defined || sim.grains.count() > 0 || sim.pair || !sim.fixes.empty() ||
        !sim.computes.empty() || sim.shapes.count() > 0)
        throw InputError("read_restart needs an empty scene: it must come before create_box, "
                         "shapes, grains and styles (or after 'clear')");
    // A complete load into a scratch scene first: any error leaves `sim` untouched. The second
    // load into `sim` repeats exactly the same steps on the same bytes.
    {
        Output quiet;
        quiet.set_screen("none");
        Simulation scratch(quiet);
        scratch.evaluator = sim.evaluator;
        try {
            load_payload(scratch, payload.data(), payload.size());
        } catch (const std::exception& e) {
            throw InputError(file + " is inconsistent: " + e.what());
        }
    }
    load_payload(sim, payload.data(), payload.size());
    sim.resume_fingerprint = dynamics_fingerprint(sim);
}

void read_file(Simulation& sim, const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw InputError("Cannot read restart file '" + path + "': it is a directory");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError("Cannot open restart file '" + path + "': " + std::strerror(errno));
    std::vector<char> bytes;
    try {
        bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    } catch (const std::exception&) {
        in.setstate(std::ios::badbit);
    }
    if (in.bad())
        throw InputError("Cannot read restart file '" + path + "': " + std::strerror(errno));
    decode(sim, bytes, path);
}

std::uint32_t dynamics_fingerprint(const Simulation& sim) {
    BinaryWriter w;
    write_dynamics(sim, w);
    return crc32_of(w.buffer().data(), w.buffer().size());
}

std::string expand_step(const std::string& name, long long step) {
    std::string out;
    for (char c : name)
        if (c == '*')
            out += std::to_string(step);
        else
            out += c;
    return out;
}

namespace {
std::string next_checkpoint_name(Simulation& sim) {
    auto& plan = sim.restart_schedule;
    if (plan.files.size() >= 2) {
        const std::string name = expand_step(plan.files[plan.next % 2], sim.step);
        plan.next = (plan.next + 1) % 2;
        return name;
    }
    const std::string& root = plan.files.at(0);
    // LAMMPS: one name without '*' gets the step appended
    if (root.find('*') == std::string::npos) return root + "." + std::to_string(sim.step);
    return expand_step(root, sim.step);
}
} // namespace

std::string write_periodic(Simulation& sim) {
    const auto& plan = sim.restart_schedule;
    if (!plan.due(sim.step)) return {};
    if (plan.last_step == sim.step) return {};
    const std::string name = next_checkpoint_name(sim);
    write_file(sim, name);
    sim.restart_schedule.last_step = sim.step;
    return name;
}

std::string write_emergency(Simulation& sim, const std::string& what) {
    // A broken state never overwrites a good checkpoint.
    const bool failed = what == "failed";
    std::string name;
    if (!failed && sim.restart_schedule.every > 0 && !sim.restart_schedule.files.empty())
        name = next_checkpoint_name(sim);
    else {
        // next to the periodic checkpoints when there are some, else in the working directory
        const auto& files = sim.restart_schedule.files;
        const std::filesystem::path dir =
            files.empty() ? std::filesystem::path() : std::filesystem::path(files[0]).parent_path();
        name =
            (dir / fmt::format("granula.{}.{}restart", sim.step, failed ? "failed." : "")).string();
    }
    write_file(sim, name);
    return name;
}

} // namespace granula::restart
