#include "facet/layout.h"

namespace facet {

RecordLayout::RecordLayout(const std::vector<IrParam>& params, bool tangent)
    : reads_tangent(tangent) {
    for (const IrParam& p : params) {
        offset.push_back(floats);
        floats += p.lanes();
    }
}

RecordLayout RecordLayout::of(const Function& fn) {
    std::vector<bool> used = fn.input_used();
    return RecordLayout(fn.params, used[kT] || used[kT + 1] || used[kT + 2]);
}

std::vector<std::string> RecordLayout::columns(const std::vector<IrParam>& params) {
    std::vector<std::string> c = {"n.x", "n.y", "n.z", "l.x", "l.y", "l.z",
                                  "v.x", "v.y", "v.z", "t.x", "t.y", "t.z"};
    for (const IrParam& p : params) {
        if (p.type == Type::Rgb)
            for (const char* ch : {".r", ".g", ".b"}) c.push_back(p.name + ch);
        else
            c.push_back(p.name);
    }
    return c;
}

}  // namespace facet
