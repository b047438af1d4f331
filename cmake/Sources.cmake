# Explicit source lists, one block per module (lowest first, as in STYLE.md).
set(VANTAGE_SOURCES
  # core
  src/core/error.cpp
  src/core/parallel.cpp
  # geometry
  src/geometry/triangle_mesh.cpp
  src/geometry/polygon.cpp
  # io
  src/io/atomic_file.cpp
  src/io/obj_writer.cpp
)

set(VANTAGE_CLI_SOURCES
  apps/vantage/main.cpp
)

set(VANTAGE_TEST_SOURCES
  tests/geometry/polygon_test.cpp
)
