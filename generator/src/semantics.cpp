#include "facet/semantics.h"

#include "facet/semantics_generic.h"

namespace facet {

double evalOp(Precision p, Op op, double x, double y, double z) {
    if (p == Precision::F32)
        return evalOpAs<float>(op, static_cast<float>(x), static_cast<float>(y),
                               static_cast<float>(z));
    return evalOpAs<double>(op, x, y, z);
}

}  // namespace facet
