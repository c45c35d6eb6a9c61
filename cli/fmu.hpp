#pragma once
// `ihi fmu SCENARIO -o NAME.fmu`: packages an FMI 2.0 co-simulation FMU of a scenario.
#include <string>

struct fmu_options {
    std::string scenario;
    std::string out;
    std::string variant = "auto";  ///< host, free or auto (free for a free manoeuvre, else host)
    std::string binary;            ///< the ihi_fmu.so to package (default: found beside the ihi executable)
    bool variables_table = false;  ///< print the variables tables (docs/fmu.md) instead
};

int run_fmu(const fmu_options& o);
