#include "data_path.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace fs = std::filesystem;

namespace ihi::cli {

std::vector<std::string> data_search_path() {
    std::vector<std::string> out;
    if (const char* env = std::getenv("IHI_DATA_DIR"); env && *env) out.emplace_back(env);
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        // <prefix>/<bindir>/ihi -> <prefix>/<datadir>
        fs::path prefix = exe.parent_path();
        for (const auto& part : fs::path(IHI_INSTALL_BINDIR)) {
            (void)part;
            prefix = prefix.parent_path();
        }
        const fs::path data = prefix / IHI_INSTALL_DATADIR;
        if (fs::is_directory(data, ec)) out.push_back(data.string());
    }
#if defined(IHI_SOURCE_TREE) && defined(IHI_BUILD_BINDIR)
    // The build tree's binary (not an installed one): the source tree it was built from.
    if (!ec && fs::equivalent(exe.parent_path(), IHI_BUILD_BINDIR, ec) &&
        fs::is_directory(fs::path(IHI_SOURCE_TREE) / "validation", ec))
        out.emplace_back(IHI_SOURCE_TREE);
#endif
    return out;
}

std::string resolve_data_path(const std::string& path) {
    std::error_code ec;
    if (path.empty() || fs::path(path).is_absolute() || fs::exists(path, ec)) return path;
    for (const std::string& dir : data_search_path()) {
        const fs::path p = fs::path(dir) / path;
        if (fs::exists(p, ec)) return p.lexically_normal().string();
    }
    return path;
}

std::string not_found_hint(const std::string& path) {
    if (fs::path(path).is_absolute()) return "";
    std::error_code ec;
    std::string s = " (a relative path, resolved against the working directory " + fs::current_path(ec).string();
    const char* env = std::getenv("IHI_DATA_DIR");
    for (const std::string& dir : data_search_path())
        s += (env && *env && dir == env ? ", then $IHI_DATA_DIR "
#ifdef IHI_SOURCE_TREE
              : dir == IHI_SOURCE_TREE ? ", then the source tree of this build "
#endif
                                       : ", then the installed data folder ") +
             dir;
    return s + ")";
}

}  // namespace ihi::cli
