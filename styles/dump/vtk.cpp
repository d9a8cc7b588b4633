#include "styles/dump/vtk.h"

#include "grains/FiniteState.h"
#include "output/AtomicFile.h"
#include "output/Outline.h"
#include "run/Simulation.h"
#ifdef GRANULA_HAVE_LIBDEFLATE
#include "src/output/vtk/DeflateCompressor.h"
#endif
#include "styles/compute/contact_pairs.h"
#include "styles/compute/coordination.h"
#include "styles/compute/s2.h"

#include <vtkAOSDataArrayTemplate.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkErrorCode.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstring>
#include <ctime>
#include <fmt/format.h>
#include <limits>
#include <system_error>

#include <csignal>
#include <pthread.h>

#include <fcntl.h>
#include <unistd.h>

namespace granula {

namespace {

constexpr const char* keyword_list = "segments precision compression level sync async pad "
                                     "fields rattlers s2 point_velocity reference every";

template <class T>
vtkSmartPointer<vtkAOSDataArrayTemplate<T>> make_array(const char* name, int components,
                                                       vtkIdType tuples) {
    auto a = vtkSmartPointer<vtkAOSDataArrayTemplate<T>>::New();
    a->SetName(name);
    a->SetNumberOfComponents(components);
    a->SetNumberOfTuples(tuples);
    return a;
}

/// Cells from CSR offsets and connectivity (vtkIdTypeArray: VTK keeps them without a copy).
vtkSmartPointer<vtkCellArray> make_cells(vtkIdTypeArray* offsets, vtkIdTypeArray* connectivity) {
    auto cells = vtkSmartPointer<vtkCellArray>::New();
    cells->SetData(offsets, connectivity);
    return cells;
}

/// Joins the loops of an outline into one polygon: each further loop is entered from the
/// nearest vertex of what is already joined and left back to it along the same segment, so the
/// two passes of the bridge cancel in the shoelace sum and the cell's area is that of the loops.
std::vector<Vec2> bridge_loops(std::vector<std::vector<Vec2>> loops) {
    if (loops.empty()) return {};
    std::vector<Vec2> joined = std::move(loops[0]);
    for (std::size_t l = 1; l < loops.size(); ++l) {
        const auto& q = loops[l];
        std::size_t best_a = 0, best_b = 0;
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t a = 0; a < joined.size(); ++a)
            for (std::size_t b = 0; b < q.size(); ++b) {
                const double d = norm2(joined[a] - q[b]);
                if (d < best) best = d, best_a = a, best_b = b;
            }
        std::vector<Vec2> next(joined.begin(),
                               joined.begin() + static_cast<std::ptrdiff_t>(best_a) + 1);
        for (std::size_t k = 0; k <= q.size(); ++k) next.push_back(q[(best_b + k) % q.size()]);
        next.insert(next.end(), joined.begin() + static_cast<std::ptrdiff_t>(best_a), joined.end());
        joined = std::move(next);
    }
    return joined;
}

} // namespace

VtkDump::VtkDump(Simulation& sim, const std::string& id, const std::string& group, const Args& args)
    : Dump(sim, id, group) {
    require_args(args, 2, "dump ID group vtk N file.*.vtp [keyword value ...]");
    const std::string& file = args[1];
    const auto star = file.find('*');
    if (star == std::string::npos || file.find('*', star + 1) != std::string::npos)
        throw InputError("dump vtk file '" + file +
                         "' must contain exactly one '*' (replaced by the step number)");
    prefix_ = file.substr(0, star);
    suffix_ = file.substr(star + 1);
    if (suffix_.size() < 4 || suffix_.substr(suffix_.size() - 4) != ".vtp")
        throw InputError("dump vtk file '" + file +
                         "' must end in .vtp (one VTK XML PolyData series per block)");
    base_ = prefix_;
    if (!base_.empty() && (base_.back() == '.' || base_.back() == '_' || base_.back() == '-'))
        base_.pop_back();
    for (int b = 0; b < block_count; ++b) {
        std::string name = base_;
        if (!name.empty() && name.back() != '/') name += '_';
        name += block_names[b];
        name += ".pvd";
        pvd_.emplace_back(name);
        pvd_.back().durability = Durability::process_crash; // dump_modify sync yes changes it
    }
    groupbit_ = sim_.groups.bit(group_);
    parse_keywords(args, 2);
}

VtkDump::~VtkDump() {
    // undump, clear, an error unwinding the deck, program exit: the snapshot in flight is
    // completed first, so no file is left half-written by a thread cut short.
    if (writer_.joinable()) writer_.join();
    if (!writer_error_.empty()) sim_.out.warning(writer_error_);
}

void VtkDump::modify(const Args& args) {
    wait_for_writer(); // the writer reads the settings
    parse_keywords(args, 0);
}

void VtkDump::parse_keywords(const Args& args, std::size_t first) {
    auto value = [&](std::size_t k) -> const std::string& {
        if (k + 1 >= args.size())
            throw InputError("dump vtk keyword '" + args[k] + "' needs a value");
        return args[k + 1];
    };
    for (std::size_t k = first; k < args.size();) {
        const std::string& key = args[k];
        if (key == "fields") {
            std::array<bool, block_count> chosen{};
            std::size_t m = k + 1;
            for (; m < args.size(); ++m) {
                const auto it = std::find_if(block_names.begin(), block_names.end(),
                                             [&](const char* n) { return args[m] == n; });
                if (it == block_names.end()) break;
                chosen[static_cast<std::size_t>(it - block_names.begin())] = true;
            }
            if (m == k + 1)
                throw InputError("dump vtk fields needs one or more of: grains contacts walls "
                                 "strain" +
                                 (m < args.size() ? " (not '" + args[m] + "')" : std::string()));
            fields_ = chosen;
            fields_set_ = true;
            k = m;
            continue;
        }
        const std::string& v = value(k);
        if (key == "segments") {
            const long long n = parse_int(v, "dump vtk segments");
            if (n < 3 || n > 100000)
                throw InputError("dump vtk segments '" + v + "' must be between 3 and 100000");
            segments_ = static_cast<int>(n);
        } else if (key == "precision") {
            if (v == "float32")
                float64_ = false;
            else if (v == "float64")
                float64_ = true;
            else
                unknown_keyword(v, "dump vtk precision", "float32 float64");
        } else if (key == "compression") {
            if (v == "on" || v == "zlib" || v == "yes")
                compressor_ = 1;
            else if (v == "lz4")
                compressor_ = 2;
            else if (v == "zlib-classic")
                compressor_ = 3;
            else if (v == "off" || v == "none" || v == "no")
                compressor_ = 0;
            else
                unknown_keyword(v, "dump vtk compression", "on zlib zlib-classic lz4 off none");
        } else if (key == "async") {
            async_ = parse_bool(v, "dump vtk async");
        } else if (key == "sync") {
            sync_ = parse_bool(v, "dump vtk sync");
            for (auto& p : pvd_)
                p.durability = sync_ ? Durability::power_loss : Durability::process_crash;
        } else if (key == "level") {
            const long long n = parse_int(v, "dump vtk level");
            if (n < 1 || n > 9) throw InputError("dump vtk level '" + v + "' must be 1-9");
            level_ = static_cast<int>(n);
        } else if (key == "pad") {
            const long long n = parse_int(v, "dump vtk pad");
            if (n < 0 || n > 20) throw InputError("dump vtk pad '" + v + "' must be 0-20");
            pad_ = static_cast<int>(n);
        } else if (key == "rattlers") {
            if (v == "none") {
                rattlers_off_ = true;
                rattler_id_.clear();
            } else if (v.rfind("c_", 0) == 0 && v.size() > 2) {
                rattlers_off_ = false;
                rattler_id_ = v.substr(2);
            } else {
                throw InputError("dump vtk rattlers '" + v +
                                 "' must be c_ID (a coordination compute) or none");
            }
        } else if (key == "s2") {
            if (v == "none") {
                s2_id_.clear();
                if (!fields_set_) fields_[strain_block] = false;
            } else if (v.rfind("c_", 0) == 0 && v.size() > 2) {
                s2_id_ = v.substr(2);
                if (!fields_set_) fields_[strain_block] = true;
            } else {
                throw InputError("dump vtk s2 '" + v + "' must be c_ID (an s2 compute) or none");
            }
        } else if (key == "point_velocity") {
            point_velocity_ = parse_bool(v, "dump vtk point_velocity");
        } else if (key == "reference") {
            if (v != "now") unknown_keyword(v, "dump vtk reference", "now");
            reset_reference_ = true;
        } else if (key == "every") {
            const long long n = parse_int(v, "dump vtk every");
            if (n <= 0) throw InputError("dump vtk every '" + v + "' must be positive");
            every = static_cast<int>(n);
        } else {
            unknown_keyword(key, "dump vtk", keyword_list);
        }
        k += 2;
    }
}

void VtkDump::init() {
    wait_for_writer(); // a failed snapshot is reported before the next run at the latest
#ifndef GRANULA_HAVE_LIBDEFLATE
    // Built without libdeflate: `compression zlib` is zlib's, as `zlib-classic`. Said once.
    static bool told = false;
    if (compressor_ == 1 && !told) {
        told = true;
        sim_.out.both("dump vtk: built without libdeflate, compression zlib uses zlib itself "
                      "(the same format, about twice as slow)\n");
    }
#endif
    groupbit_ = sim_.groups.bit(group_);
    s2_ = nullptr;
    if (!s2_id_.empty()) {
        Compute* c = sim_.find_compute(s2_id_);
        if (!c) throw InputError("dump vtk s2: no compute 'c_" + s2_id_ + "'");
        s2_ = dynamic_cast<S2Compute*>(c);
        if (!s2_) throw InputError("dump vtk s2: compute '" + s2_id_ + "' is not an s2 compute");
    }
    if (fields_[strain_block] && !s2_)
        throw InputError("dump vtk fields strain needs an s2 compute: dump_modify " + id_ +
                         " s2 c_ID");
    rattlers_ = nullptr;
    if (rattlers_off_) return;
    if (!rattler_id_.empty()) {
        Compute* c = sim_.find_compute(rattler_id_);
        if (!c) throw InputError("dump vtk rattlers: no compute 'c_" + rattler_id_ + "'");
        rattlers_ = dynamic_cast<CoordinationCompute*>(c);
        if (!rattlers_)
            throw InputError("dump vtk rattlers: compute '" + rattler_id_ +
                             "' is not a coordination compute");
        return;
    }
    for (auto& c : sim_.computes)
        if (auto* coordination = dynamic_cast<CoordinationCompute*>(c.get())) {
            rattlers_ = coordination;
            return;
        }
}

std::filesystem::path VtkDump::file_for_step(Block b, long long step) const {
    std::string name = base_;
    if (!name.empty() && name.back() != '/') name += '_';
    name += block_names[b];
    if (base_.size() < prefix_.size()) name += prefix_.back(); // the separator before `*`
    name += pad_ > 0 ? fmt::format("{:0{}d}", step, pad_) : fmt::format("{}", step);
    name += suffix_;
    return name;
}

bool VtkDump::contacts_current() const {
    return sim_.contacts.record && sim_.contacts.step == sim_.step;
}

const std::vector<Vec2>& VtkDump::outline(int shape) {
    const auto row = static_cast<std::size_t>(shape);
    if (outlines_.size() < sim_.shapes.count()) {
        outlines_.resize(sim_.shapes.count());
        outline_segments_.resize(sim_.shapes.count(), 0);
    }
    if (outline_segments_[row] != segments_) {
        outlines_[row] = bridge_loops(shape_outline(sim_.shapes, shape, segments_));
        outline_segments_[row] = segments_;
    }
    return outlines_[row];
}

void VtkDump::add_time(vtkPolyData& out) const {
    // ParaView reads "TimeValue" as the time of a file opened on its own, outside the .pvd.
    auto time = make_array<double>("TimeValue", 1, 1);
    time->SetValue(0, sim_.time);
    auto step = make_array<long long>("Step", 1, 1);
    step->SetValue(0, sim_.step);
    out.GetFieldData()->AddArray(time);
    out.GetFieldData()->AddArray(step);
}

template <class ArrayT>
vtkSmartPointer<ArrayT> VtkDump::pooled(const char* name, int components, std::size_t tuples) {
    using Value = typename ArrayT::ValueType;
    if (pool_used_ == pool_.size()) pool_.emplace_back();
    std::vector<std::byte>& memory = pool_[pool_used_++];
    const std::size_t values = static_cast<std::size_t>(components) * tuples;
    // Never empty, so that an array of no tuples still has a valid pointer.
    if (memory.size() < std::max<std::size_t>(values * sizeof(Value), 16))
        memory.resize(std::max<std::size_t>(values * sizeof(Value), 16));
    auto a = vtkSmartPointer<ArrayT>::New();
    if (name) a->SetName(name);
    a->SetNumberOfComponents(components);
    a->SetArray(reinterpret_cast<Value*>(memory.data()), static_cast<vtkIdType>(values),
                /*save: the pool owns the memory*/ 1);
    return a;
}

template <class T>
vtkSmartPointer<vtkAOSDataArrayTemplate<T>> VtkDump::pooled_array(const char* name, int components,
                                                                  vtkIdType tuples) {
    return pooled<vtkAOSDataArrayTemplate<T>>(name, components, static_cast<std::size_t>(tuples));
}

vtkSmartPointer<vtkIdTypeArray> VtkDump::pooled_ids(std::size_t values) {
    return pooled<vtkIdTypeArray>(nullptr, 1, values);
}

vtkSmartPointer<vtkCellArray> VtkDump::separate_lines(std::size_t n) {
    auto offset_array = pooled_ids(n + 1), connectivity_array = pooled_ids(2 * n);
    vtkIdType* offsets = offset_array->GetPointer(0);
    vtkIdType* connectivity = connectivity_array->GetPointer(0);
    offsets[0] = 0;
    for (std::size_t c = 0; c < n; ++c) {
        connectivity[2 * c] = static_cast<vtkIdType>(2 * c);
        connectivity[2 * c + 1] = static_cast<vtkIdType>(2 * c + 1);
        offsets[c + 1] = static_cast<vtkIdType>(2 * (c + 1));
    }
    return make_cells(offset_array, connectivity_array);
}

vtkSmartPointer<vtkPolyData> VtkDump::build(Block b) {
    // Shapes defined after the last run must not meet a stale cache.
    if (outlines_.size() > sim_.shapes.count()) outlines_.clear(), outline_segments_.clear();
    vtkSmartPointer<vtkPolyData> data;
    switch (b) {
    case grains_block:
        data = float64_ ? grains_data<double>() : grains_data<float>();
        break;
    case contacts_block:
        data = float64_ ? contacts_data<double>() : contacts_data<float>();
        break;
    case walls_block:
        data = float64_ ? walls_data<double>() : walls_data<float>();
        break;
    default:
        if (!s2_) throw InputError("dump vtk: the strain block needs an s2 compute (keyword s2)");
        data = float64_ ? strain_data<double>() : strain_data<float>();
        break;
    }
    add_time(*data);
    return data;
}

template <class Real> vtkSmartPointer<vtkPolyData> VtkDump::grains_data() {
    const Grains& g = sim_.grains;
    const std::size_t n = g.count();
    std::vector<std::size_t> rows;
    rows.reserve(n);
    std::size_t npoints = 0;
    for (std::size_t i = 0; i < n; ++i)
        if (g.mask[i] & groupbit_) {
            rows.push_back(i);
            npoints += outline(g.shape[i]).size();
        }
    const auto ncells = static_cast<vtkIdType>(rows.size());

    auto points = pooled_array<Real>("Points", 3, static_cast<vtkIdType>(npoints));
    auto point_v = point_velocity_
                       ? pooled_array<Real>("velocity", 3, static_cast<vtkIdType>(npoints))
                       : nullptr;
    auto offset_array = pooled_ids(rows.size() + 1), connectivity_array = pooled_ids(npoints);
    vtkIdType* offsets = offset_array->GetPointer(0);
    vtkIdType* connectivity = connectivity_array->GetPointer(0);
    offsets[0] = 0;
    Real* p = points->GetPointer(0);
    Real* pv = point_v ? point_v->GetPointer(0) : nullptr;
    std::size_t k = 0;
    for (std::size_t c = 0; c < rows.size(); ++c) {
        const std::size_t i = rows[c];
        const double cs = std::cos(g.theta[i]), sn = std::sin(g.theta[i]), s = g.size[i];
        for (const Vec2 u : outline(g.shape[i])) {
            const Vec2 r{s * (cs * u.x - sn * u.y), s * (sn * u.x + cs * u.y)};
            p[3 * k] = static_cast<Real>(g.x[i].x + r.x);
            p[3 * k + 1] = static_cast<Real>(g.x[i].y + r.y);
            p[3 * k + 2] = 0;
            if (pv) {
                pv[3 * k] = static_cast<Real>(g.v[i].x - g.omega[i] * r.y);
                pv[3 * k + 1] = static_cast<Real>(g.v[i].y + g.omega[i] * r.x);
                pv[3 * k + 2] = 0;
            }
            connectivity[k] = static_cast<vtkIdType>(k);
            ++k;
        }
        offsets[c + 1] = static_cast<vtkIdType>(k);
    }

    int max_tag = 0;
    for (int t : g.tag) max_tag = std::max(max_tag, t);
    if (reference_theta_.size() < static_cast<std::size_t>(max_tag) + 1)
        reference_theta_.resize(static_cast<std::size_t>(max_tag) + 1,
                                std::numeric_limits<double>::quiet_NaN());

    auto id = pooled_array<int>("id", 1, ncells);
    auto shape = pooled_array<int>("shape", 1, ncells);
    auto alpha = pooled_array<Real>("alpha", 1, ncells);
    auto size = pooled_array<Real>("size", 1, ncells);
    auto velocity = pooled_array<Real>("velocity", 3, ncells);
    auto omega = pooled_array<Real>("angular_velocity", 1, ncells);
    auto rotation = pooled_array<Real>("rotation", 1, ncells);
    for (std::size_t c = 0; c < rows.size(); ++c) {
        const std::size_t i = rows[c];
        const auto cell = static_cast<vtkIdType>(c);
        id->SetValue(cell, g.tag[i]);
        shape->SetValue(cell, g.shape[i]);
        alpha->SetValue(cell, static_cast<Real>(sim_.shapes[g.shape[i]].alpha));
        size->SetValue(cell, static_cast<Real>(g.size[i]));
        velocity->SetTypedComponent(cell, 0, static_cast<Real>(g.v[i].x));
        velocity->SetTypedComponent(cell, 1, static_cast<Real>(g.v[i].y));
        velocity->SetTypedComponent(cell, 2, 0);
        omega->SetValue(cell, static_cast<Real>(g.omega[i]));
        double& ref = reference_theta_[static_cast<std::size_t>(g.tag[i])];
        if (std::isnan(ref) || reset_reference_) ref = g.theta[i];
        rotation->SetValue(cell, static_cast<Real>(g.theta[i] - ref));
    }
    reset_reference_ = false;

    auto data = vtkSmartPointer<vtkPolyData>::New();
    auto pts = vtkSmartPointer<vtkPoints>::New();
    pts->SetData(points);
    data->SetPoints(pts);
    data->SetPolys(make_cells(offset_array, connectivity_array));
    vtkCellData* cd = data->GetCellData();
    cd->AddArray(id);
    cd->AddArray(shape);
    cd->AddArray(alpha);
    cd->AddArray(size);
    cd->AddArray(velocity);
    cd->AddArray(omega);
    cd->AddArray(rotation);
    if (contacts_current()) {
        // Contact points touching each grain this step, walls included.
        std::vector<int> count(n, 0);
        for (const ContactPoint& cp : sim_.contacts.points) {
            ++count[static_cast<std::size_t>(cp.i)];
            if (cp.j >= 0) ++count[static_cast<std::size_t>(cp.j)];
        }
        auto contacts = pooled_array<int>("contacts", 1, ncells);
        for (std::size_t c = 0; c < rows.size(); ++c)
            contacts->SetValue(static_cast<vtkIdType>(c), count[rows[c]]);
        cd->AddArray(contacts);
        if (rattlers_) {
            const auto& flags = rattlers_->rattler_flags();
            auto rattler = pooled_array<unsigned char>("rattler", 1, ncells);
            for (std::size_t c = 0; c < rows.size(); ++c)
                rattler->SetValue(static_cast<vtkIdType>(c), flags[rows[c]]);
            cd->AddArray(rattler);
        }
    }
    if (point_v) data->GetPointData()->AddArray(point_v);
    return data;
}

template <class Real> vtkSmartPointer<vtkPolyData> VtkDump::contacts_data() {
    const Grains& g = sim_.grains;
    std::vector<const ContactPoint*> selected;
    std::vector<unsigned char> pair_class;
    if (contacts_current()) {
        const auto& table = sim_.contacts.points;
        auto in_group = [&](int row) { return row < 0 || (g.mask[row] & groupbit_) != 0; };
        NeighbourContacts pairs;
        pairs.build(sim_.contacts, g, sim_.shapes, groupbit_, PointSelection::all, true);
        std::vector<unsigned char> class_of_row(table.size(), 0);
        for (const NeighbourContact& c : pairs.pairs) {
            // 0-3: the study's (i)-(iv); 4, 5: polygon CE, EE; 6: a wall.
            const auto code = static_cast<unsigned char>(c.with_wall() ? 6 : int(c.kind));
            const int* r = pairs.rows(c);
            for (int q = 0; q < c.points; ++q) class_of_row[static_cast<std::size_t>(r[q])] = code;
        }
        for (std::size_t k = 0; k < table.size(); ++k)
            if (in_group(table[k].i) && in_group(table[k].j)) {
                selected.push_back(&table[k]);
                pair_class.push_back(class_of_row[k]);
            }
    }
    // Two points of its own per line, so that a per-line point value (fn) is not blurred at a
    // grain centre shared by several contacts: ParaView's Tube filter then sizes each contact by
    // its own force, with no Cell Data to Point Data step.
    const auto ncells = static_cast<vtkIdType>(selected.size());
    auto points = pooled_array<Real>("Points", 3, 2 * ncells);
    auto point_fn = pooled_array<Real>("fn", 1, 2 * ncells);
    Real* p = points->GetPointer(0);
    auto fn = pooled_array<Real>("fn", 1, ncells);
    auto ft = pooled_array<Real>("ft", 1, ncells);
    auto force = pooled_array<Real>("force", 3, ncells);
    auto normal = pooled_array<Real>("normal", 3, ncells);
    auto overlap = pooled_array<Real>("overlap", 1, ncells);
    auto type = pooled_array<unsigned char>("type", 1, ncells);
    auto cls = pooled_array<unsigned char>("class", 1, ncells);
    auto sliding = pooled_array<unsigned char>("sliding", 1, ncells);
    auto id1 = pooled_array<int>("id1", 1, ncells);
    auto id2 = pooled_array<int>("id2", 1, ncells);
    auto wall = pooled_array<int>("wall", 1, ncells);
    for (std::size_t c = 0; c < selected.size(); ++c) {
        const ContactPoint& cp = *selected[c];
        const auto cell = static_cast<vtkIdType>(c);
        const Vec2 a = g.x[static_cast<std::size_t>(cp.i)];
        const Vec2 b = cp.with_wall() ? cp.x : g.x[static_cast<std::size_t>(cp.j)];
        p[6 * c] = static_cast<Real>(a.x);
        p[6 * c + 1] = static_cast<Real>(a.y);
        p[6 * c + 2] = 0;
        p[6 * c + 3] = static_cast<Real>(b.x);
        p[6 * c + 4] = static_cast<Real>(b.y);
        p[6 * c + 5] = 0;
        point_fn->SetValue(2 * cell, static_cast<Real>(cp.fn));
        point_fn->SetValue(2 * cell + 1, static_cast<Real>(cp.fn));
        const Vec2 f = cp.force();
        fn->SetValue(cell, static_cast<Real>(cp.fn));
        ft->SetValue(cell, static_cast<Real>(cp.ft));
        force->SetTypedComponent(cell, 0, static_cast<Real>(f.x));
        force->SetTypedComponent(cell, 1, static_cast<Real>(f.y));
        force->SetTypedComponent(cell, 2, 0);
        normal->SetTypedComponent(cell, 0, static_cast<Real>(cp.n.x));
        normal->SetTypedComponent(cell, 1, static_cast<Real>(cp.n.y));
        normal->SetTypedComponent(cell, 2, 0);
        overlap->SetValue(cell, static_cast<Real>(cp.overlap));
        type->SetValue(cell, static_cast<unsigned char>(cp.type));
        cls->SetValue(cell, pair_class[c]);
        sliding->SetValue(cell, cp.sliding ? 1 : 0);
        id1->SetValue(cell, g.tag[static_cast<std::size_t>(cp.i)]);
        id2->SetValue(cell, cp.with_wall() ? 0 : g.tag[static_cast<std::size_t>(cp.j)]);
        wall->SetValue(cell, cp.with_wall() ? cp.wall_side() : -1);
    }
    auto data = vtkSmartPointer<vtkPolyData>::New();
    auto pts = vtkSmartPointer<vtkPoints>::New();
    pts->SetData(points);
    data->SetPoints(pts);
    data->SetLines(separate_lines(selected.size()));
    vtkCellData* cd = data->GetCellData();
    for (vtkAbstractArray* a : std::initializer_list<vtkAbstractArray*>{
             fn, ft, force, normal, overlap, type, cls, sliding, id1, id2, wall})
        cd->AddArray(a);
    data->GetPointData()->SetScalars(point_fn);
    return data;
}

template <class Real> vtkSmartPointer<vtkPolyData> VtkDump::walls_data() {
    const Box& box = sim_.box;
    std::vector<int> sides;
    if (box.defined)
        for (int s = 0; s < 4; ++s)
            if (box.wall[s].exists) sides.push_back(s);
    const auto ncells = static_cast<vtkIdType>(sides.size());
    auto points = pooled_array<Real>("Points", 3, 2 * ncells);
    auto side = pooled_array<int>("side", 1, ncells);
    auto force = pooled_array<Real>("force", 1, ncells);
    auto shear = pooled_array<Real>("shear", 1, ncells);
    auto stress = pooled_array<Real>("stress", 1, ncells);
    auto velocity = pooled_array<Real>("velocity", 1, ncells);
    auto normal = pooled_array<Real>("normal", 3, ncells);
    auto contacts = pooled_array<int>("contacts", 1, ncells);
    const double x0 = box.wall[xlo].position, x1 = box.wall[xhi].position;
    const double y0 = box.wall[ylo].position, y1 = box.wall[yhi].position;
    for (std::size_t c = 0; c < sides.size(); ++c) {
        const int s = sides[c];
        const double pos = box.wall[s].position;
        const Vec2 a = s < 2 ? Vec2{pos, y0} : Vec2{x0, pos};
        const Vec2 b = s < 2 ? Vec2{pos, y1} : Vec2{x1, pos};
        const auto cell = static_cast<vtkIdType>(c);
        points->SetTypedTuple(
            2 * cell,
            std::array<Real, 3>{static_cast<Real>(a.x), static_cast<Real>(a.y), 0}.data());
        points->SetTypedTuple(
            2 * cell + 1,
            std::array<Real, 3>{static_cast<Real>(b.x), static_cast<Real>(b.y), 0}.data());
        const Wall& w = box.wall[s];
        const Vec2 nrm = Box::normal(s);
        side->SetValue(cell, s);
        force->SetValue(cell, static_cast<Real>(w.force));
        shear->SetValue(cell, static_cast<Real>(w.shear));
        stress->SetValue(cell, static_cast<Real>(box.length(s) > 0 ? box.stress(s) : 0.0));
        velocity->SetValue(cell, static_cast<Real>(w.velocity));
        normal->SetTypedComponent(cell, 0, static_cast<Real>(nrm.x));
        normal->SetTypedComponent(cell, 1, static_cast<Real>(nrm.y));
        normal->SetTypedComponent(cell, 2, 0);
        contacts->SetValue(cell, w.contacts);
    }
    auto data = vtkSmartPointer<vtkPolyData>::New();
    auto pts = vtkSmartPointer<vtkPoints>::New();
    pts->SetData(points);
    data->SetPoints(pts);
    data->SetLines(separate_lines(sides.size()));
    vtkCellData* cd = data->GetCellData();
    for (vtkAbstractArray* a : std::initializer_list<vtkAbstractArray*>{side, force, shear, stress,
                                                                        velocity, normal, contacts})
        cd->AddArray(a);
    return data;
}

template <class Real> vtkSmartPointer<vtkPolyData> VtkDump::strain_data() {
    // The s2 compute's own triangulation of the reference centres, drawn on the current
    // centres: a shear band shows as a strip of high I_d.
    const auto& triangles = s2_->triangles();
    const auto& id = s2_->deviatoric_strain();
    const auto& now = s2_->current_positions();
    const auto& ref = s2_->reference_positions();
    const auto& tags = s2_->reference_tags();
    const auto npoints = static_cast<vtkIdType>(now.size());
    const auto ncells = static_cast<vtkIdType>(triangles.size());
    auto points = pooled_array<Real>("Points", 3, npoints);
    auto displacement = pooled_array<Real>("displacement", 3, npoints);
    auto tag = pooled_array<int>("id", 1, npoints);
    for (vtkIdType q = 0; q < npoints; ++q) {
        const auto k = static_cast<std::size_t>(q);
        const Vec2 u = now[k] - ref[k];
        points->SetTypedComponent(q, 0, static_cast<Real>(now[k].x));
        points->SetTypedComponent(q, 1, static_cast<Real>(now[k].y));
        points->SetTypedComponent(q, 2, 0);
        displacement->SetTypedComponent(q, 0, static_cast<Real>(u.x));
        displacement->SetTypedComponent(q, 1, static_cast<Real>(u.y));
        displacement->SetTypedComponent(q, 2, 0);
        tag->SetValue(q, tags[k]);
    }
    auto offset_array = pooled_ids(triangles.size() + 1),
         connectivity_array = pooled_ids(3 * triangles.size());
    vtkIdType* offsets = offset_array->GetPointer(0);
    vtkIdType* connectivity = connectivity_array->GetPointer(0);
    offsets[0] = 0;
    auto deviatoric = pooled_array<Real>("I_d", 1, ncells);
    for (std::size_t c = 0; c < triangles.size(); ++c) {
        for (int m = 0; m < 3; ++m)
            connectivity[3 * c + static_cast<std::size_t>(m)] = triangles[c][m];
        offsets[c + 1] = static_cast<vtkIdType>(3 * (c + 1));
        deviatoric->SetValue(static_cast<vtkIdType>(c), static_cast<Real>(id[c]));
    }
    auto data = vtkSmartPointer<vtkPolyData>::New();
    auto pts = vtkSmartPointer<vtkPoints>::New();
    pts->SetData(points);
    data->SetPoints(pts);
    data->SetPolys(make_cells(offset_array, connectivity_array));
    data->GetCellData()->AddArray(deviatoric);
    data->GetPointData()->AddArray(displacement);
    data->GetPointData()->AddArray(tag);
    return data;
}

void VtkDump::write_piece(vtkPolyData& data, const std::filesystem::path& path) {
    AtomicFile file(path);
    auto writer = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
    writer->SetInputData(&data);
    writer->SetFileName(file.temp_path().c_str());
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff(); // raw binary: base64 would add a third to the size
    writer->SetHeaderTypeToUInt64();
    if (data.GetNumberOfPoints() < INT_MAX && data.GetNumberOfCells() < INT_MAX / 64)
        writer->SetIdTypeToInt32();
    if (compressor_ == 0) {
        writer->SetCompressorTypeToNone();
#ifdef GRANULA_HAVE_LIBDEFLATE
    } else if (compressor_ == 1) {
        // zlib format by libdeflate; the file still names vtkZLibDataCompressor. One compressor
        // per dump, used only by the one thread writing its snapshot.
        if (!deflate_) deflate_ = vtkSmartPointer<DeflateCompressor>::New();
        deflate_->SetCompressionLevel(level_);
        writer->SetCompressor(deflate_);
#endif
    } else { // lz4, zlib-classic, and zlib when built without libdeflate
        compressor_ == 2 ? writer->SetCompressorTypeToLZ4() : writer->SetCompressorTypeToZLib();
        writer->SetCompressionLevel(level_);
    }
    errno = 0;
    const int ok = writer->Write();
    const int error = errno; // the failed write(2)'s reason, before anything else runs
    const unsigned long code = writer->GetErrorCode();
    if (ok != 1 || code != vtkErrorCode::NoError) {
        // VTK names a failed stream "OutOfDiskSpaceError" whatever the cause: the system's
        // reason says what happened, VTK's code only what VTK guessed.
        std::string reason = error != 0 ? std::strerror(error)
                             : code == vtkErrorCode::OutOfDiskSpaceError
                                 ? std::strerror(ENOSPC)
                                 : vtkErrorCode::GetStringFromErrorCode(code);
        throw RunError("dump vtk: cannot write '" + path.string() + "' (via '" +
                       file.temp_path().filename().string() + "'): " + reason + " (any previous '" +
                       path.filename().string() + "' is left as it was)");
    }
    // With `sync yes`, on disk before the rename, so that after a power cut the series never
    // names a hollow file. Without it, the rename alone keeps a killed run's series whole.
    if (sync_) {
        const int fd = ::open(file.temp_path().c_str(), O_RDONLY);
        if (fd >= 0) {
            ::fsync(fd);
            ::close(fd);
        }
    }
    file.commit();
}

namespace {
double thread_cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}
} // namespace

void VtkDump::write_snapshot(const Snapshot& snapshot) {
    const auto start = std::chrono::steady_clock::now();
    const double cpu = thread_cpu_seconds();
    for (const Piece& piece : snapshot.pieces) {
        write_piece(*piece.data, piece.path);
        // Listed only once the file is whole under its final name.
        pvd_[piece.block].add(snapshot.step, snapshot.time, piece.path);
        std::error_code ec;
        const auto bytes = std::filesystem::file_size(piece.path, ec);
        if (!ec) cost_.bytes += static_cast<double>(bytes);
    }
    cost_.writing += seconds_since(start);
    cost_.writing_cpu += thread_cpu_seconds() - cpu;
}

void VtkDump::write() {
    if (const std::string broken = non_finite_state(sim_.box, sim_.grains); !broken.empty())
        throw RunError(fmt::format("Dump {} cannot write step {}: {}", id(), sim_.step, broken));
    const auto start = std::chrono::steady_clock::now();
    wait_for_writer(); // at most one snapshot in flight: bounded memory, snapshots in order
    cost_.waiting += seconds_since(start);
    const auto built = std::chrono::steady_clock::now();
    Snapshot& snapshot = in_flight_;
    snapshot.step = sim_.step;
    snapshot.time = sim_.time;
    pool_used_ = 0; // the writer is done with every buffer
    for (int b = 0; b < block_count; ++b) {
        if (!fields_[b]) continue;
        const auto block = static_cast<Block>(b);
        snapshot.pieces.push_back({block, file_for_step(block, sim_.step), build(block)});
    }
    cost_.building += seconds_since(built);
    ++cost_.snapshots;
    const std::string failed =
        fmt::format("dump {}: the snapshot of step {} was not written: ", id_, snapshot.step);
    if (async_) {
        // The writer (and the threads VTK starts from it) must not take SIGINT/SIGTERM: the
        // main thread's run loop acts on them.
        sigset_t stops, previous;
        sigemptyset(&stops);
        sigaddset(&stops, SIGINT);
        sigaddset(&stops, SIGTERM);
        pthread_sigmask(SIG_BLOCK, &stops, &previous);
        try {
            writer_ = std::thread([this, failed] {
                try {
                    write_snapshot(in_flight_);
                } catch (const std::exception& e) {
                    writer_error_ = failed + e.what();
                } catch (...) { // nothing may escape a thread: it would end the program
                    writer_error_ = failed + "unknown error";
                }
            });
        } catch (const std::system_error&) {
            // No thread to be had: write on this one below.
        }
        pthread_sigmask(SIG_SETMASK, &previous, nullptr);
        if (writer_.joinable()) return;
    }
    const auto written = std::chrono::steady_clock::now();
    try {
        write_snapshot(snapshot);
    } catch (const std::exception& e) {
        in_flight_ = {};
        throw RunError(failed + e.what());
    }
    cost_.writing_here += seconds_since(written);
    in_flight_ = {};
}

void VtkDump::wait_for_writer() {
    if (writer_.joinable()) writer_.join();
    in_flight_ = {};
    if (!writer_error_.empty()) {
        const std::string message = std::move(writer_error_);
        writer_error_.clear();
        throw RunError(message);
    }
}

void VtkDump::finish() {
    wait_for_writer();
    if (cost_.snapshots == 0) return;
    // What the snapshots cost since the last report: the run's own thread (building the arrays,
    // waiting for the writer, writing when async is off) and the writing itself.
    const double n = cost_.snapshots, ms = 1e3 / n;
    sim_.out.both(fmt::format(
        "dump {}: {} snapshots, {:.3g} MB each; on the run's thread {:.3g} ms each ({:.3g} "
        "building, {:.3g} waiting for the writer, {:.3g} writing); writing {:.3g} ms each "
        "({:.3g} ms CPU) {}\n",
        id_, cost_.snapshots, cost_.bytes / n * 1e-6,
        (cost_.building + cost_.waiting + cost_.writing_here) * ms, cost_.building * ms,
        cost_.waiting * ms, cost_.writing_here * ms, cost_.writing * ms, cost_.writing_cpu * ms,
        async_ ? "in the background" : "on the run's thread"));
    cost_ = {};
}

} // namespace granula

GRANULA_DUMP("vtk", granula::VtkDump);
