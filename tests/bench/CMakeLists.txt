# The benchmark's peer (Mesa's llvmpipe through OSMesa), built when OSMesa is installed.
pkg_check_modules(OSMESA QUIET IMPORTED_TARGET osmesa)
if(OSMESA_FOUND)
  enable_language(C)
  add_executable(llvmpipe_peer llvmpipe_peer.c)
  target_link_libraries(llvmpipe_peer PRIVATE PkgConfig::OSMESA m)
else()
  message(STATUS "The llvmpipe benchmark peer is not built: install libosmesa6-dev (apt-get install libosmesa6-dev)")
endif()
