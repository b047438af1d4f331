#pragma once
// Mesh files written by a test, and the error load_mesh gives on them.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "vantage/core/error.hpp"
#include "vantage/io/mesh.hpp"

namespace vantage::testing {

/// Writes `bytes` to `dir`/`name` (binary, as given); returns the path.
inline std::string write_bytes(const std::string& dir, const std::string& name, const std::string& bytes) {
  const std::string p = dir + "/" + name;
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

/// The error load_mesh throws on `path`, checked to be one line naming the file with exit code 2
/// (the CLI's); "no error" when it loads.
inline std::string mesh_load_error(const std::string& path, const Budget& budget = {}) {
  try {
    io::MeshLoadOptions o;
    o.budget = budget;
    io::load_mesh(path, o);
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_EQ(e.exit_code(), 2) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    EXPECT_EQ(m.rfind(path, 0), 0u) << m;
    return m;
  }
  return "no error";
}

}  // namespace vantage::testing
