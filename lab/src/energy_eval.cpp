// The energy lab's evaluation layer: a unit's functions in double (compiled for the standard
// library, interpreted otherwise) and BRDFs built from them.
#include <cmath>
#include <stdexcept>

#include "facet/driver.h"
#include "facet/emit.h"
#include "facet/lab/energy.h"
#include "facet/layout.h"
#include "facet/runtime/cpu.h"
#include "facet/runtime/judge.h"

namespace facet::energy {

std::unique_ptr<Library> Library::standard() {
    return fromProgram(loadProgram({}), true);
}

std::unique_ptr<Library> Library::fromProgram(std::unique_ptr<Program> prog, bool stdlib,
                                              size_t unit) {
    std::vector<Unit> units = unitsOf(*prog, stdlib);
    if (unit >= units.size()) throw std::runtime_error("energy lab: no such unit");
    std::unique_ptr<Library> lib(new Library());
    lib->fns_ = functionsOf(units[unit], Precision::F64);
    lib->prog_ = std::move(prog);
    // The standard library's compiled double batch is the same IR printed as C++; it is used
    // only for the standard library's own unit, where the names are the library's.
    const bool builtin = stdlib && units[unit].name == "facet_stdlib";
    for (const Function& fn : lib->fns_) {
        const void* batch = nullptr;
        if (builtin) {
            const rt::CpuModel* m = rt::CpuLibrary::builtin().find(fn.name);
            if (m && m->kind == abiKind(fn) && m->record_floats == recordSize(fn) && m->f64)
                batch = reinterpret_cast<const void*>(m->f64);
        }
        lib->batch_.push_back(batch);
    }
    return lib;
}

const Function* Library::find(const std::string& name) const {
    for (const Function& fn : fns_)
        if (fn.name == name) return &fn;
    return nullptr;
}

size_t Library::recordSize(const Function& fn) {
    return RecordLayout::of(fn).floats;
}

bool Library::compiled(const Function& fn) const {
    if (interpret_only_) return false;
    size_t i = static_cast<size_t>(&fn - fns_.data());
    return i < fns_.size() && batch_[i] != nullptr;
}

void Library::evaluate(const Function& fn, size_t count, const double* const* columns,
                       double* out) const {
    const size_t rs = recordSize(fn);
    if (compiled(fn)) {
        auto batch = reinterpret_cast<FacetBatchF64>(const_cast<void*>(batch_[&fn - fns_.data()]));
        // Scratch reused across calls (thread_local: no allocation per batch).
        thread_local std::vector<double> r, g, b;
        r.resize(count), g.resize(count), b.resize(count);
        double* outs[3] = {r.data(), g.data(), b.data()};
        batch(count, columns, outs);
        for (size_t i = 0; i < count; ++i) {
            out[3 * i] = r[i];
            out[3 * i + 1] = g[i];
            out[3 * i + 2] = b[i];
        }
        return;
    }
    std::vector<double> rec(rs);
    const RecordLayout layout = RecordLayout::of(fn);
    for (size_t i = 0; i < count; ++i) {
        for (size_t c = 0; c < rs; ++c) rec[c] = columns[c][i];
        rt::evaluateF64(fn, rec.data(), out + 3 * i, &layout);
    }
}

std::vector<double> defaultsOf(const Function& fn) {
    std::vector<double> v;
    for (const IrParam& p : fn.params)
        for (uint32_t l = 0; l < p.lanes(); ++l) v.push_back(p.default_value[l]);
    return v;
}

bool setParam(const Function& fn, std::vector<double>& values, const std::string& name, double x) {
    size_t off = 0;
    for (const IrParam& p : fn.params) {
        if (p.name == name) {
            for (uint32_t l = 0; l < p.lanes(); ++l) values.at(off + l) = x;
            return true;
        }
        off += p.lanes();
    }
    return false;
}

void evaluateBrdf(const Library& lib, const Brdf& brdf, size_t count, const Vec3* L, const Vec3* V,
                  double* out) {
    // Geometry columns shared by every factor: N = (0, 0, 1), T = (1, 0, 0).
    thread_local std::vector<std::vector<double>> geo(RecordLayout::kGeometry), pcols;
    thread_local std::vector<double> tmp;
    thread_local std::vector<const double*> cols;
    for (auto& c : geo) c.resize(count);
    for (size_t i = 0; i < count; ++i) {
        geo[0][i] = 0, geo[1][i] = 0, geo[2][i] = 1;
        geo[3][i] = L[i].x, geo[4][i] = L[i].y, geo[5][i] = L[i].z;
        geo[6][i] = V[i].x, geo[7][i] = V[i].y, geo[8][i] = V[i].z;
        geo[9][i] = 1, geo[10][i] = 0, geo[11][i] = 0;
    }
    for (size_t i = 0; i < 3 * count; ++i) out[i] = brdf.scale;
    tmp.resize(3 * count);
    for (const Factor& f : brdf.factors) {
        if (pcols.size() < f.params.size()) pcols.resize(f.params.size());
        for (size_t k = 0; k < f.params.size(); ++k) pcols[k].assign(count, f.params[k]);
        cols.clear();
        for (auto& c : geo) cols.push_back(c.data());
        for (size_t k = 0; k < f.params.size(); ++k) cols.push_back(pcols[k].data());
        if (cols.size() != Library::recordSize(*f.fn))
            throw std::runtime_error("energy lab: wrong parameter count for " + f.fn->name);
        lib.evaluate(*f.fn, count, cols.data(), tmp.data());
        for (size_t i = 0; i < 3 * count; ++i) out[i] *= tmp[i];
    }
    for (size_t i = 0; i < count; ++i) {
        const double nol = L[i].z, nov = V[i].z;
        const bool lit = nol > 0 && nov > 0;
        for (int c = 0; c < 3; ++c) {
            double& o = out[3 * i + c];
            if (!lit)
                o = 0;
            else if (brdf.divide_by_4_nol_nov)
                o /= 4 * nol * nov;
        }
    }
}

}  // namespace facet::energy
