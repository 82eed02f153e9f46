# The imported target sphaml::hypre (hypre's headers and library), for sphaml::mpi: made the
# same way by sphaml's own build and by find_package(sphaml COMPONENTS mpi).
if(NOT TARGET sphaml::hypre)
  find_path(SPHAML_HYPRE_INCLUDE_DIR HYPRE.h PATH_SUFFIXES hypre)
  find_library(SPHAML_HYPRE_LIBRARY NAMES HYPRE)
  if(SPHAML_HYPRE_INCLUDE_DIR AND SPHAML_HYPRE_LIBRARY)
    add_library(sphaml::hypre UNKNOWN IMPORTED)
    # SYSTEM: hypre's headers are not -Wpedantic clean.
    set_target_properties(sphaml::hypre PROPERTIES
      IMPORTED_LOCATION "${SPHAML_HYPRE_LIBRARY}"
      INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${SPHAML_HYPRE_INCLUDE_DIR}"
      INTERFACE_INCLUDE_DIRECTORIES "${SPHAML_HYPRE_INCLUDE_DIR}")
  endif()
endif()
