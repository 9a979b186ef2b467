// Parsing one file of the description language into a Module.
#pragma once

#include "facet/ast.h"

namespace facet {

/// Parses `file`; throws CompileError at the first syntax error.
Module parse(const SourceFile& file);

}  // namespace facet
