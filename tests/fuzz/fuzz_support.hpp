#pragma once
// Writes a fuzz input to a file in a private folder laid out like the repository
// (tmp/ihi-fuzz-PID/validation/terry_fox/input.toml, tmp/.../hulls -> the real hulls), so that
// relative hull paths in scenario inputs resolve. Only ihi::error may escape the loaders: any
// other exception, crash or sanitizer report is a finding.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace fuzz {
inline std::string input_path(const char* name) {
    namespace fs = std::filesystem;
    static const fs::path root = [] {
        const fs::path r = fs::temp_directory_path() / ("ihi-fuzz-" + std::to_string(::getpid()));
        fs::create_directories(r / "validation" / "terry_fox");
        std::error_code ec;
        fs::create_directory_symlink(fs::path(IHI_SOURCE_DIR) / "hulls", r / "hulls", ec);
        return r;
    }();
    return (root / "validation" / "terry_fox" / name).string();
}
inline std::string write_input(const char* name, const std::uint8_t* data, std::size_t size) {
    const std::string p = input_path(name);
    std::ofstream(p, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    return p;
}
}  // namespace fuzz
