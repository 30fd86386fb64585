# continuum: Janssen-type continuum models of the silo column (library + the `continuum` CLI).
add_library(siloscope_continuum
  src/closed_form.cpp
  src/density_profile.cpp
  src/grid.cpp
  src/janssen_model.cpp
  src/k_models.cpp
  src/ode_solver.cpp
  src/profile_model.cpp
  src/sundials_handles.cpp
)
add_library(Siloscope::continuum ALIAS siloscope_continuum)
target_include_directories(siloscope_continuum PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(siloscope_continuum PUBLIC cxx_std_20)
# Position-independent, so that the Python module (a shared object) can link it.
set_target_properties(siloscope_continuum PROPERTIES POSITION_INDEPENDENT_CODE ON)
# SUNDIALS stays private: no SUNDIALS type appears in a public header.
target_link_libraries(siloscope_continuum PRIVATE
  SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
  SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared)

add_executable(continuum app/main.cpp)
target_link_libraries(continuum PRIVATE Siloscope::continuum CLI11::CLI11)
