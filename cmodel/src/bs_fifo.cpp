// bs_fifo is a class template (cmodel/include/blinkspot/model/bs_fifo.hpp); the word types of
// blinkspot_top's two FIFOs are instantiated here once.
#include "blinkspot/model/bs_fifo.hpp"

#include "blinkspot/model/bs_record_builder.hpp"

namespace blinkspot::model {

template class bs_fifo<std::uint64_t>;  // output FIFO: {tuser, tlast, tdata}
template class bs_fifo<RecordItem>;     // record builder's item FIFO

}  // namespace blinkspot::model
