# The Ipopt adapter on textbook problems (HS071) with AutoDiff gradients.
auvform_add_test(optim_ipopt_adapter_test SOURCES ipopt_adapter_test.cpp LIBS auvform_ipopt)
