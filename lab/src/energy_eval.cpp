// The energy lab's evaluation layer: a unit's functions in double (compiled for the standard
// library, interpreted otherwise) and BRDFs built from them.
#include <algorithm>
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

void Library::evaluateColumns(const Function& fn, size_t count, const double* const* columns,
                              double* const out[3]) const {
    if (compiled(fn)) {
        auto batch = reinterpret_cast<FacetBatchF64>(const_cast<void*>(batch_[&fn - fns_.data()]));
        batch(count, columns, out);
        return;
    }
    const RecordLayout layout = RecordLayout::of(fn);
    std::vector<double> rec(layout.floats);
    for (size_t i = 0; i < count; ++i) {
        for (size_t c = 0; c < rec.size(); ++c) rec[c] = columns[c][i];
        double v[3];
        rt::evaluateF64(fn, rec.data(), v, &layout);
        for (int c = 0; c < 3; ++c) out[c][i] = v[c];
    }
}

void Library::evaluate(const Function& fn, size_t count, const double* const* columns,
                       double* out) const {
    // Scratch reused across calls (thread_local: no allocation per batch).
    thread_local std::vector<double> r, g, b;
    r.resize(count), g.resize(count), b.resize(count);
    double* outs[3] = {r.data(), g.data(), b.data()};
    evaluateColumns(fn, count, columns, outs);
    for (size_t i = 0; i < count; ++i) {
        out[3 * i] = r[i];
        out[3 * i + 1] = g[i];
        out[3 * i + 2] = b[i];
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

BrdfColumns::BrdfColumns(const Library& lib, const Brdf& brdf)
    : lib_(lib), brdf_(brdf), geo_(RecordLayout::kGeometry) {
    for (const Factor& f : brdf.factors)
        if (RecordLayout::kGeometry + f.params.size() != Library::recordSize(*f.fn))
            throw std::runtime_error("energy lab: wrong parameter count for " + f.fn->name);
    params_.resize(brdf.factors.size());
    cols_.resize(brdf.factors.size());
}

void BrdfColumns::resize(size_t n) {
    n_ = n;
    // Geometry: N = (0, 0, 1), T = (1, 0, 0); L and V the caller's.
    for (auto& c : geo_) c.assign(n, 0.0);
    std::fill(geo_[2].begin(), geo_[2].end(), 1.0);
    std::fill(geo_[9].begin(), geo_[9].end(), 1.0);
    for (size_t k = 0; k < brdf_.factors.size(); ++k) {
        const Factor& f = brdf_.factors[k];
        params_[k].resize(f.params.size());
        cols_[k].clear();
        for (auto& c : geo_) cols_[k].push_back(c.data());
        for (size_t p = 0; p < f.params.size(); ++p) {
            params_[k][p].assign(n, f.params[p]);
            cols_[k].push_back(params_[k][p].data());
        }
    }
    for (int c = 0; c < 3; ++c) out_[c].resize(n), tmp_[c].resize(n);
}

void BrdfColumns::evaluate(size_t count) {
    double* o[3] = {out_[0].data(), out_[1].data(), out_[2].data()};
    double* t[3] = {tmp_[0].data(), tmp_[1].data(), tmp_[2].data()};
    for (int c = 0; c < 3; ++c) std::fill(o[c], o[c] + count, brdf_.scale);
    for (size_t k = 0; k < brdf_.factors.size(); ++k) {
        lib_.evaluateColumns(*brdf_.factors[k].fn, count, cols_[k].data(), t);
        for (int c = 0; c < 3; ++c)
            for (size_t i = 0; i < count; ++i) o[c][i] *= t[c][i];
    }
    // The horizon rule, and the microfacet denominator where the G has no visibility form
    // (as selects: the quotient of an unlit pair is computed and dropped, so the loop vectorizes).
    const double* nol = l(2);
    const double* nov = v(2);
    const bool divide = brdf_.divide_by_4_nol_nov;
    for (size_t i = 0; i < count; ++i) {
        const bool lit = nol[i] > 0 && nov[i] > 0;
        const double d = 4 * nol[i] * nov[i];
        for (int c = 0; c < 3; ++c) {
            const double x = o[c][i];
            o[c][i] = !lit ? 0 : divide ? x / d : x;
        }
    }
}

void evaluateBrdf(const Library& lib, const Brdf& brdf, size_t count, const Vec3* L, const Vec3* V,
                  double* out) {
    BrdfColumns fr(lib, brdf);
    fr.resize(count);
    double* l[3] = {fr.l(0), fr.l(1), fr.l(2)};
    double* v[3] = {fr.v(0), fr.v(1), fr.v(2)};
    for (size_t i = 0; i < count; ++i) {
        l[0][i] = L[i].x, l[1][i] = L[i].y, l[2][i] = L[i].z;
        v[0][i] = V[i].x, v[1][i] = V[i].y, v[2][i] = V[i].z;
    }
    fr.evaluate(count);
    for (size_t i = 0; i < count; ++i)
        for (int c = 0; c < 3; ++c) out[3 * i + c] = fr.out(c)[i];
}

}  // namespace facet::energy
