// The emission core's own templates (templates/mex.c.in, slots.m.in: the
// MEX gateway every front end gets, emit/mex.hpp), compiled into tfgen_emit
// by tfgen_embed_templates (codegen/emit/CMakeLists.txt).
#pragma once

#include <string>

namespace tfgen {

// The text of templates/<file_name>; throws std::logic_error for another name.
const std::string& emit_template_text(const std::string& file_name);

}  // namespace tfgen
