#include "estimator/estimator_registry.h"

#include "estimator/ekf.h"
#include "estimator/mhe_estimator.h"
#include "estimator/truth_estimator.h"

namespace ft {

EstimatorRegistry& estimatorRegistry() {
  static EstimatorRegistry registry = [] {
    EstimatorRegistry r("estimator");
    r.add(truthEstimatorComponent());
    r.add(mheComponent());
    r.add(ekfComponent());
    return r;
  }();
  return registry;
}

}  // namespace ft
