# auvform_ipopt: the generic optimisation adapter (a templated objective, AutoDiff
# gradients, one Ipopt TNLP). The only target that links Ipopt; depends on common/ only.
add_library(auvform_ipopt ipopt_adapter.cpp)
target_link_libraries(auvform_ipopt PUBLIC auvform_common PRIVATE PkgConfig::IPOPT)
