#include "lbfgs_optimizer.hpp"
#include "poiplan/plugin.hpp"

POIPLAN_PLUGINS(poiplan::makeOptimizerPlugin<poiplan::optim::LbfgsOptimizer>(
    "nlopt_lbfgs", "1.1.0",
    "Eq. (13) with L-BFGS (NLopt's, or our own: parameter backend) over the map's fused distance "
    "field",
    poiplan::optim::LbfgsOptimizer::schema()))
