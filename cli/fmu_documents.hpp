#pragma once
// The documents of an FMU, generated from its variables table (fmu/variables.hpp).
#include <string>

#include "variables.hpp"

namespace ihi::fmu {

/// modelDescription.xml of the FMU (FMI 2.0 co-simulation).
std::string model_description_xml(variant v, const scenario& s, const std::string& guid, const std::string& generation_time);
/// OspModelDescription.xml (OSP interface specification 1.0.1): the mechanical ports and groups.
std::string osp_model_description_xml(variant v);
/// The variables as a Markdown table (docs/fmu.md) and as an HTML document (documentation/index.html).
std::string variables_markdown(variant v);
std::string documentation_html(variant v, const scenario& s);

}  // namespace ihi::fmu
