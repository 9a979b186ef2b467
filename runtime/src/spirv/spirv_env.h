// The SPIRV-Tools environment of a SpirvEnv (tools.cpp), shared by the compiler and the tools.
#pragma once

#include <spirv-tools/libspirv.h>

#include "facet/runtime/spirv.h"

namespace facet::rt {

spv_target_env toolsEnv(SpirvEnv env);

}  // namespace facet::rt
