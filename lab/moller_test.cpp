#include "lab/moller_test.h"

#include "accel/instance_accel_build.h"

namespace tessera {

template class InstanceAccel<WideBlas<8>, WideTlas<8>, BestIsa<8>, MollerTest>;

}  // namespace tessera
