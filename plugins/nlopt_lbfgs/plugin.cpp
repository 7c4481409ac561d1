#include "lbfgs_optimizer.hpp"
#include "poiplan/plugin.hpp"

POIPLAN_PLUGINS(poiplan::makeOptimizerPlugin<poiplan::optim::LbfgsOptimizer>(
    "nlopt_lbfgs", "1.0.0", "Eq. (13) with NLopt's L-BFGS over the map's fused distance field",
    poiplan::optim::LbfgsOptimizer::schema()))
