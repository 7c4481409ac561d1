#include "ipopt_optimizer.hpp"
#include "poiplan/plugin.hpp"

POIPLAN_PLUGINS(poiplan::makeOptimizerPlugin<poiplan::optim::IpoptOptimizer>(
    "ipopt", "1.0.0",
    "Eq. (13) with |v| <= v_max and |a| <= a_max as inequality constraints, solved by Ipopt",
    poiplan::optim::IpoptOptimizer::schema()))
