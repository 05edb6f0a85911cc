# The models library: the physics every engine and the config factory share, with no
# protocol and no transport: contact formulas and sub-models with their registry, the contact
# law, the drag laws with their registry, the fluid forces and the drag kick, insertion, the
# domain's geometry and faces, the random stream, the one range type.
add_library(cfddem_models
  src/Range.cpp
  src/ContactKernels.cpp
  src/ContactRegistry.cpp
  src/ContactLaw.cpp
  src/Insertion.cpp
  src/EngineSupport.cpp
  src/drag/DragRegistry.cpp
  src/drag/Stokes.cpp
  src/drag/SchillerNaumann.cpp
  src/drag/Gidaspow.cpp
  src/drag/DiFelice.cpp
  src/drag/Beetstra.cpp)
target_include_directories(cfddem_models PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cfddem_models PUBLIC cfddem_common PRIVATE cfddem_warnings)
