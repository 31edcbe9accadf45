# Independent CPU reference ray caster (double precision), used by the GPU-vs-CPU tests and the
# benchmark's exact counts. No GL.
add_library(tc_refcast STATIC CpuRayCaster.cpp Pinhole.cpp Refine.cpp GlobeCaster.cpp GlobeWedge.cpp
            CurvedCaster.cpp StackReference.cpp)
tc_target_defaults(tc_refcast)
target_link_libraries(tc_refcast PUBLIC tc_clipmap tc_geo)
