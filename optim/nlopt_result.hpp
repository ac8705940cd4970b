#pragma once
/// @file
/// NLopt's result codes as names, for the reports of the searches that use NLopt (the
/// adversary's baselines, tune's outer search). Header-only: the users link NLopt.

#include <nlopt.hpp>

namespace auvform {
namespace optim {

/// "SUCCESS", "MAXEVAL_REACHED", … ; "FAILURE" for the failure codes.
inline const char* NloptResultName(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "SUCCESS";
    case nlopt::STOPVAL_REACHED: return "STOPVAL_REACHED";
    case nlopt::FTOL_REACHED: return "FTOL_REACHED";
    case nlopt::XTOL_REACHED: return "XTOL_REACHED";
    case nlopt::MAXEVAL_REACHED: return "MAXEVAL_REACHED";
    case nlopt::MAXTIME_REACHED: return "MAXTIME_REACHED";
    case nlopt::FORCED_STOP: return "FORCED_STOP";
    case nlopt::ROUNDOFF_LIMITED: return "ROUNDOFF_LIMITED";
    default: return "FAILURE";
  }
}

}  // namespace optim
}  // namespace auvform
