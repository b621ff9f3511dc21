// The monitor's templates (templates/roa.hpp.in, roa.h.in), compiled into
// tfgen_roa by tfgen_embed_templates (codegen/emit/CMakeLists.txt).
#pragma once

#include <string>

namespace tfgen {

// The text of templates/<file_name>; throws std::logic_error for another name.
const std::string& roa_template_text(const std::string& file_name);

}  // namespace tfgen
