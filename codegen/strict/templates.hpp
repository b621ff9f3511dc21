// The templates of the strict-feedback front end (templates/strict*.in and
// the shared jacobian.h{pp}.in), compiled into tfgen_strict by
// tfgen_embed_templates.
#pragma once

#include <string>

namespace tfgen {

// The text of templates/<file_name>; throws std::logic_error for another name.
const std::string& strict_template_text(const std::string& file_name);

}  // namespace tfgen
