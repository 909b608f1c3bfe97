// bs_axil_regs: C++ twin of rtl/bs_axil_regs.v. AXI4-Lite slave with the register map of
// docs/interfaces.md section 3: validated configuration, sticky RW1C status, counters.
#pragma once

#include <cstdint>

namespace blinkspot::model {

class bs_axil_regs {
 public:
  struct Inputs {
    std::uint32_t awaddr = 0;
    bool awvalid = false;
    std::uint32_t wdata = 0;
    std::uint32_t wstrb = 0;
    bool wvalid = false;
    bool bready = false;
    std::uint32_t araddr = 0;
    bool arvalid = false;
    bool rready = false;
    // status and events
    std::uint32_t frame_count = 0;
    bool in_frame = false;
    bool active_enable = false;
    bool core_busy = false;  // blinkspot_top: data of a frame in the core
    bool malformed = false;
    std::uint32_t rec_drop = 0;
    std::uint32_t region_drop = 0;
    bool record_done = false;
    std::uint32_t record_flags = 0;
    bool img_drop = false;
    bool frame_drop = false;  // bs_labeler: a frame not labeled (descriptor queue full)
  };
  struct Outputs {
    bool awready = false;
    bool wready = false;
    std::uint32_t bresp = 0;
    bool bvalid = false;
    bool arready = false;
    std::uint32_t rdata = 0;
    std::uint32_t rresp = 0;
    bool rvalid = false;
    bool cfg_enable = false;
    std::uint32_t cfg_mode = 0;
    std::uint32_t cfg_width = 0;
    std::uint32_t cfg_height = 0;
    std::uint32_t cfg_theta_b = 0;
    std::uint32_t cfg_theta_l = 0;
    bool clear = false;
  };

  bs_axil_regs(int max_width, int max_height, int max_labels);
  void reset();
  Outputs outputs() const;
  void step(const Inputs& in);

 private:
  std::uint32_t max_width_;
  std::uint32_t max_height_;
  std::uint32_t max_labels_;
  bool aw_full_q = false;
  std::uint32_t aw_addr_q = 0;
  bool w_full_q = false;
  std::uint32_t w_data_q = 0;
  std::uint32_t w_strb_q = 0;
  bool bvalid_q = false;
  std::uint32_t bresp_q = 0;
  bool rvalid_q = false;
  std::uint32_t rresp_q = 0;
  std::uint32_t rdata_q = 0;
  bool cfg_enable_q = false;
  std::uint32_t cfg_mode_q = 0;
  std::uint32_t cfg_width_q = 0;
  std::uint32_t cfg_height_q = 0;
  std::uint32_t cfg_theta_b_q = 0;
  std::uint32_t cfg_theta_l_q = 0;
  bool clear_q = false;
  std::uint32_t status_q = 0;
  std::uint32_t status_w1c_q = 0;  // the W1C mask of the clock before's STATUS write
  std::uint32_t status_set_q = 0;  // the events of the clock before (the mask does not clear them)
  bool status_rej_q = false;       // the clock before's write was rejected (CONFIG_REJECTED)
  std::uint32_t malformed_count_q = 0;
  std::uint32_t dropped_records_q = 0;
  std::uint32_t exhausted_count_q = 0;
  std::uint32_t dropped_regions_q = 0;
  std::uint32_t record_count_q = 0;
  bool core_busy_q = false;  // STATUS.BUSY, sampled (one clock behind the pipeline)
};

}  // namespace blinkspot::model
