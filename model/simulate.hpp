#pragma once
/// @file
/// The definitions of Simulate and CheckState (model/simulator.hpp): the fixed-step RK4
/// loop and Boost.Odeint's Dormand–Prince 5(4). Include this header only where a
/// simulation is run: Odeint is the costliest header of the project to compile.

#include "model/rk4.hpp"
#include "model/simulator.hpp"
#include "model/simulator-inl.hpp"
