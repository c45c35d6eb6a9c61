// modelDescription.xml, OspModelDescription.xml, the docs/fmu.md table and documentation/index.html,
// all from the one variables table.
#include "fmu_documents.hpp"

#include <sstream>

#include "ihi/error.hpp"
#include "ihi/scenario.hpp"
#include "ihi/version.hpp"
#include "svg_plot.hpp"

namespace ihi::fmu {

using cli::html_escape;

namespace {

std::string start_text(const variable& x, const values& s) {
    switch (x.type) {
        case kind::real: return format_real(s.real[static_cast<std::size_t>(x.index)]);
        case kind::integer: return std::to_string(s.integer[static_cast<std::size_t>(x.index)]);
        case kind::boolean: return s.boolean[static_cast<std::size_t>(x.index)] ? "true" : "false";
        case kind::string: return s.string[static_cast<std::size_t>(x.index)];
    }
    return "";
}

void units_xml(std::ostringstream& o, const char* indent) {
    o << indent << "<UnitDefinitions>\n";
    for (const unit_def& u : unit_definitions()) {
        o << indent << "  <Unit name=\"" << html_escape(u.name) << "\"><BaseUnit";
        if (u.kg) o << " kg=\"" << u.kg << "\"";
        if (u.m) o << " m=\"" << u.m << "\"";
        if (u.s) o << " s=\"" << u.s << "\"";
        if (u.rad) o << " rad=\"" << u.rad << "\"";
        o << "/></Unit>\n";
    }
    o << indent << "</UnitDefinitions>\n";
}

const variable& by_name(variant v, const std::string& name) {
    for (const variable& x : variables(v))
        if (x.name == name) return x;
    throw error(errc::invalid_input, "FMU variable table: no variable " + name);
}

// A variable's description for this scenario: the drift inputs say what the scenario's own drift
// is (the table of variables is the same for every scenario).
std::string description_for(const variable& x, const scenario& s) {
    if (x.index != r_ice_drift_vx && x.index != r_ice_drift_vy) return x.description;
    if (x.type != kind::real) return x.description;
    const ice_drift_def& d = s.model.ice_drift;
    std::string own;
    if (s.model.open_water)
        own = "none: open water";
    else if (d.empty())
        own = "none: still ice";
    else if (d.t.size() == 1)
        own = "constant (" + format_real(d.vx.front()) + ", " + format_real(d.vy.front()) + ") m/s";
    else
        own = "a table of " + std::to_string(d.t.size()) + " samples over t = " + format_real(d.t.front()) + " .. " +
              format_real(d.t.back()) + " s, starting at (" + format_real(d.vx.front()) + ", " +
              format_real(d.vy.front()) + ") m/s";
    const std::string key = "the scenario's own drift";
    std::string out = x.description;
    if (const auto at = out.find(key); at != std::string::npos) out.insert(at + key.size(), " (" + own + ")");
    return out;
}

}  // namespace

std::string model_description_xml(variant v, const scenario& s, const std::string& guid, const std::string& generation_time) {
    const values start = start_values(s, v);
    std::ostringstream o;
    const std::string id = model_identifier(v);
    o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"" << id << "\" guid=\"" << guid << "\"\n"
      << "  description=\"" << html_escape(std::string("ihi ship in level ice (IHI model), ") +
                                          (v == variant::host ? "host-driven: the simulator owns the ship's dynamics" : "free: ihi integrates the ship") +
                                          "; scenario " + s.name) << "\"\n"
      << "  version=\"" << library_version() << "\" generationTool=\"ihi " << library_version() << "\" generationDateAndTime=\""
      << generation_time << "\"\n"
      << "  variableNamingConvention=\"structured\" numberOfEventIndicators=\"0\">\n"
      << "  <CoSimulation modelIdentifier=\"" << id << "\" needsExecutionTool=\"false\" canHandleVariableCommunicationStepSize=\"true\"\n"
      << "    canInterpolateInputs=\"false\" maxOutputDerivativeOrder=\"0\" canRunAsynchronuously=\"false\"\n"
      << "    canBeInstantiatedOnlyOncePerProcess=\"false\" canNotUseMemoryManagementFunctions=\"true\"\n"
      << "    canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\" providesDirectionalDerivative=\"false\"/>\n";
    units_xml(o, "  ");
    o << "  <LogCategories>\n"
      << "    <Category name=\"logStatusError\" description=\"calls that return fmi2Error: the reason\"/>\n"
      << "    <Category name=\"logStatusDiscard\" description=\"steps that return fmi2Discard: the reason\"/>\n"
      << "    <Category name=\"logAll\" description=\"every call (when debug logging is on)\"/>\n"
      << "  </LogCategories>\n";
    o << "  <DefaultExperiment startTime=\"0\" stopTime=\"" << format_real(s.duration) << "\" stepSize=\"" << format_real(s.model.dt) << "\"/>\n";
    o << "  <ModelVariables>\n";
    std::vector<int> outputs;
    int index = 0;
    for (const variable& x : variables(v)) {
        ++index;
        o << "    <!-- " << index << " -->\n"
          << "    <ScalarVariable name=\"" << html_escape(x.name) << "\" valueReference=\"" << x.vr() << "\" description=\""
          << html_escape(description_for(x, s)) << "\"\n      causality=\"" << name_of(x.causal) << "\" variability=\"" << name_of(x.var) << "\"";
        const bool has_start = x.causal != causality::output;
        if (x.causal == causality::output) {
            o << " initial=\"calculated\"";
            outputs.push_back(index);
        } else if (x.causal != causality::input) {
            o << " initial=\"exact\"";
        }
        o << ">\n      <" << name_of(x.type);
        if (!x.unit.empty()) o << " unit=\"" << html_escape(x.unit) << "\"";
        if (has_start) o << " start=\"" << html_escape(start_text(x, start)) << "\"";
        o << "/>\n    </ScalarVariable>\n";
    }
    o << "  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n";
    for (int k : outputs) o << "      <Unknown index=\"" << k << "\"/>\n";
    o << "    </Outputs>\n    <InitialUnknowns>\n";
    for (int k : outputs) o << "      <Unknown index=\"" << k << "\"/>\n";
    o << "    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n";
    return o.str();
}

std::string osp_model_description_xml(variant v) {
    std::ostringstream o;
    auto var = [&](const char* indent, const std::string& name, const char* axis) {
        const variable& x = by_name(v, name);
        o << indent << "<Variable ref=\"" << x.name << "\"";
        if (!x.unit.empty()) o << " unit=\"" << x.unit << "\"";
        o << " axis=\"" << axis << "\"/>\n";
    };
    auto group = [&](const char* indent, const char* type, const std::string& name, const std::vector<std::pair<std::string, const char*>>& vs) {
        o << indent << "<" << type << " name=\"" << name << "\">\n";
        for (const auto& [n, a] : vs) var((std::string(indent) + "  ").c_str(), n, a);
        o << indent << "</" << type << ">\n";
    };
    o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<!-- ihi " << model_identifier(v) << ": variable groups for the Open Simulation Platform (OSP interface specification 1.0.1). -->\n"
      << "<OspModelDescription xmlns=\"https://open-simulation-platform.com/OspModelDescription/1.0.1\" version=\"1.0\">\n";
    units_xml(o, "  ");
    o << "  <VariableGroups>\n";
    // The schema's sequence fixes the order: Generic, Force, Torque, LinearVelocity,
    // AngularVelocity, LinearDisplacement, AngularDisplacement, LinearMechanicalPort, AngularMechanicalPort.
    o << "    <Generic name=\"ice_load_modules\">\n";
    for (const char* m : {"breaking", "clearing", "buoyancy"})
        group("      ", "Force", std::string(m) + "_force", {{std::string("ice_load.") + m + ".X", "x"}, {std::string("ice_load.") + m + ".Y", "y"}});
    for (const char* m : {"breaking", "clearing", "buoyancy"})
        group("      ", "Torque", std::string(m) + "_moment", {{std::string("ice_load.") + m + ".N", "z"}});
    o << "    </Generic>\n";
    if (v == variant::host) {
        group("    ", "LinearVelocity", "ice_drift_velocity", {{"ice_drift_vx", "x"}, {"ice_drift_vy", "y"}});
        group("    ", "LinearDisplacement", "position", {{"ship.x", "x"}, {"ship.y", "y"}});
        group("    ", "AngularDisplacement", "heading", {{"ship.psi", "z"}});
        o << "    <LinearMechanicalPort name=\"hull_linear\">\n";
        group("      ", "Force", "ice_force", {{"ice_load.total.X", "x"}, {"ice_load.total.Y", "y"}});
        group("      ", "LinearVelocity", "body_velocity", {{"ship.u", "x"}, {"ship.v", "y"}});
        o << "    </LinearMechanicalPort>\n    <AngularMechanicalPort name=\"hull_angular\">\n";
        group("      ", "Torque", "ice_moment", {{"ice_load.total.N", "z"}});
        group("      ", "AngularVelocity", "yaw_rate", {{"ship.r", "z"}});
        o << "    </AngularMechanicalPort>\n";
    } else {
        group("    ", "Force", "ice_force", {{"ice_load.total.X", "x"}, {"ice_load.total.Y", "y"}});
        group("    ", "Force", "hydrodynamic_force", {{"hydro_load.total.X", "x"}, {"hydro_load.total.Y", "y"}});
        group("    ", "Torque", "ice_moment", {{"ice_load.total.N", "z"}});
        group("    ", "Torque", "hydrodynamic_moment", {{"hydro_load.total.N", "z"}});
        group("    ", "LinearVelocity", "body_velocity", {{"ship.u", "x"}, {"ship.v", "y"}});
        group("    ", "LinearVelocity", "ice_drift_velocity", {{"ice_drift_vx", "x"}, {"ice_drift_vy", "y"}});
        group("    ", "AngularVelocity", "yaw_rate", {{"ship.r", "z"}});
        group("    ", "LinearDisplacement", "position", {{"ship.x", "x"}, {"ship.y", "y"}});
        group("    ", "AngularDisplacement", "heading", {{"ship.psi", "z"}});
    }
    o << "  </VariableGroups>\n</OspModelDescription>\n";
    return o.str();
}

std::string variables_markdown(variant v) {
    std::ostringstream o;
    o << "| name | vr | type | causality | variability | unit | description |\n|---|---|---|---|---|---|---|\n";
    for (const variable& x : variables(v))
        o << "| `" << x.name << "` | " << x.vr() << " | " << name_of(x.type) << " | " << name_of(x.causal) << " | " << name_of(x.var) << " | "
          << (x.unit.empty() ? "-" : x.unit) << " | " << x.description << " |\n";
    return o.str();
}

std::string documentation_html(variant v, const scenario& s) {
    const values start = start_values(s, v);
    std::ostringstream o;
    o << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" << model_identifier(v) << "</title></head><body>\n"
      << "<h1>" << model_identifier(v) << ": ihi ship in level ice, FMI 2.0 co-simulation</h1>\n"
      << "<p>Scenario <code>" << html_escape(s.name) << "</code> (resources/), model step dt = " << format_real(s.model.dt)
      << " s. A communication step advances the model to the multiple of dt nearest to the new communication point, "
         "so the model time never differs from the master's by more than dt/2.</p>\n"
      << "<p>Frames and signs: body axes x forward, y starboard; heading and yaw rate bow to starboard positive; loads on the hull "
         "about the centre of mass. Units SI.</p>\n<table border=\"1\">\n<tr><th>name</th><th>vr</th><th>type</th><th>causality</th>"
         "<th>variability</th><th>unit</th><th>start</th><th>description</th></tr>\n";
    for (const variable& x : variables(v))
        o << "<tr><td>" << x.name << "</td><td>" << x.vr() << "</td><td>" << name_of(x.type) << "</td><td>" << name_of(x.causal) << "</td><td>"
          << name_of(x.var) << "</td><td>" << html_escape(x.unit) << "</td><td>"
          << (x.causal == causality::output ? "" : html_escape(start_text(x, start))) << "</td><td>" << html_escape(description_for(x, s))
          << "</td></tr>\n";
    o << "</table>\n</body></html>\n";
    return o.str();
}


}  // namespace ihi::fmu
