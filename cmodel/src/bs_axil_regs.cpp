#include "blinkspot/model/bs_axil_regs.hpp"

#include <algorithm>

#include "blinkspot/params.hpp"

namespace blinkspot::model {

namespace {
constexpr std::uint32_t kRespOkay = 0;
constexpr std::uint32_t kRespSlverr = 2;
constexpr std::uint32_t kStrbAll = 0xFu;
constexpr std::uint32_t kWordAddrMask = 0xFCu;  // awaddr[1:0] / araddr[1:0] ignored
constexpr std::uint32_t kStickyMask = (1u << (kStatusConfigRejected + 1)) - 1u;
constexpr std::uint32_t kModeShift = 1;  // CONTROL[2:1]
constexpr std::uint32_t kModeMask = (1u << kModeBits) - 1u;
constexpr std::uint32_t kModeInvalid = 3u;
constexpr std::uint32_t kAlignMask = 3u;  // WIDTH/HEIGHT multiple of 4
constexpr std::uint32_t kSizeMask = (1u << kImageSizeBits) - 1u;
constexpr std::uint32_t kThetaBMask = (1u << kThetaBBits) - 1u;
constexpr std::uint32_t kThetaLMask = (1u << kThetaLBits) - 1u;
constexpr int kHalfShift = kHalfWordBits;  // MAX_SIZE: MAX_HEIGHT in the high half-word
}  // namespace

bs_axil_regs::bs_axil_regs(int max_width, int max_height, int max_labels)
    : max_width_(static_cast<std::uint32_t>(max_width)),
      max_height_(static_cast<std::uint32_t>(max_height)),
      max_labels_(static_cast<std::uint32_t>(max_labels)) {
  reset();
}

void bs_axil_regs::reset() {
  aw_full_q = w_full_q = false;
  aw_addr_q = w_data_q = w_strb_q = 0;
  bvalid_q = rvalid_q = false;
  bresp_q = rresp_q = rdata_q = 0;
  cfg_enable_q = false;
  cfg_mode_q = kModeRecords;
  cfg_width_q = std::min<std::uint32_t>(kDefaultSize, max_width_);
  cfg_height_q = std::min<std::uint32_t>(kDefaultSize, max_height_);
  cfg_theta_b_q = kDefaultThetaB;
  cfg_theta_l_q = kDefaultThetaL;
  clear_q = false;
  status_q = status_w1c_q = status_set_q = 0;
  status_rej_q = false;
  malformed_count_q = dropped_records_q = exhausted_count_q = dropped_regions_q = 0;
  record_count_q = 0;
  core_busy_q = false;
}

bs_axil_regs::Outputs bs_axil_regs::outputs() const {
  Outputs o;
  o.awready = !aw_full_q;
  o.wready = !w_full_q;
  o.bresp = bresp_q;
  o.bvalid = bvalid_q;
  o.arready = !rvalid_q;
  o.rdata = rdata_q;
  o.rresp = rresp_q;
  o.rvalid = rvalid_q;
  o.cfg_enable = cfg_enable_q;
  o.cfg_mode = cfg_mode_q;
  o.cfg_width = cfg_width_q;
  o.cfg_height = cfg_height_q;
  o.cfg_theta_b = cfg_theta_b_q;
  o.cfg_theta_l = cfg_theta_l_q;
  o.clear = clear_q;
  return o;
}

void bs_axil_regs::step(const Inputs& in) {
  // write decode (registers before this edge)
  const bool do_write = aw_full_q && w_full_q && !bvalid_q;
  const std::uint32_t waddr = aw_addr_q & kWordAddrMask;
  const bool strb_ok = w_strb_q == kStrbAll;
  const std::uint32_t w_mode = (w_data_q >> kModeShift) & kModeMask;
  const std::uint32_t d = w_data_q;
  bool w_mapped = true;
  bool w_valid_value = true;
  switch (waddr) {
    case kRegId:
    case kRegVersion:
    case kRegMaxSize:
    case kRegMaxLabels:
    case kRegStatus:
    case kRegFrameCount:
    case kRegMalformedCount:
    case kRegDroppedRecords:
    case kRegExhaustedCount:
    case kRegDroppedRegions:
    case kRegRecordCount:
    case kRegCommand:
      break;
    case kRegControl:
      w_valid_value = w_mode != kModeInvalid;
      break;
    case kRegWidth:
      w_valid_value =
          (d & kAlignMask) == 0 && d >= static_cast<std::uint32_t>(kMinWidth) && d <= max_width_;
      break;
    case kRegHeight:
      w_valid_value =
          (d & kAlignMask) == 0 && d >= static_cast<std::uint32_t>(kMinHeight) && d <= max_height_;
      break;
    case kRegThetaL:
      w_valid_value = d >= 1 && d <= static_cast<std::uint32_t>(kMaxThetaL);
      break;
    case kRegThetaB:
      w_valid_value = d <= kThetaBMask;  // 8 bits: larger values rejected, not truncated
      break;
    default:
      w_mapped = false;
  }
  const bool w_ok = do_write && strb_ok && w_mapped && w_valid_value;
  const bool w_rejected = do_write && strb_ok && w_mapped && !w_valid_value;
  const bool w_clear = w_ok && waddr == kRegCommand && (d & 1u);
  const std::uint32_t w1c = (w_ok && waddr == kRegStatus) ? d & kStickyMask : 0u;

  std::uint32_t status_set = 0;
  if (in.malformed) status_set |= 1u << kStatusMalformed;
  if (in.record_done && (in.record_flags & (1u << kFlagLabelsExhausted)))
    status_set |= 1u << kStatusLabelsExhausted;
  if (in.region_drop != 0) status_set |= 1u << kStatusRegionsDropped;
  if (in.record_done && (in.record_flags & (1u << kFlagLabelerOverrun)))
    status_set |= 1u << kStatusLabelerOverrun;
  if (in.rec_drop != 0 || in.img_drop || in.frame_drop) status_set |= 1u << kStatusRecordDropped;
  // STATUS as a read sees it: the write of the clock before is folded in here, its clear not
  // taking the events of its own clock (RTL status_now)
  const std::uint32_t status_rej = status_rej_q ? 1u << kStatusConfigRejected : 0u;
  const std::uint32_t status_now = (status_q & ~(status_w1c_q & ~status_set_q)) | status_rej;

  // read decode
  const std::uint32_t raddr = in.araddr & kWordAddrMask;
  std::uint32_t rdata = 0;
  bool r_mapped = true;
  switch (raddr) {
    case kRegId:
      rdata = kIdValue;
      break;
    case kRegVersion:
      rdata = kVersionValue;
      break;
    case kRegMaxSize:
      rdata = max_width_ | (max_height_ << kHalfShift);
      break;
    case kRegMaxLabels:
      rdata = max_labels_;
      break;
    case kRegControl:
      rdata = (cfg_enable_q ? 1u : 0u) | (cfg_mode_q << kModeShift);
      break;
    case kRegWidth:
      rdata = cfg_width_q;
      break;
    case kRegHeight:
      rdata = cfg_height_q;
      break;
    case kRegThetaB:
      rdata = cfg_theta_b_q;
      break;
    case kRegThetaL:
      rdata = cfg_theta_l_q;
      break;
    case kRegStatus:
      rdata = status_now | (in.in_frame ? 1u << kStatusInFrame : 0u) |
              (in.active_enable ? 1u << kStatusActiveEnable : 0u) |
              (core_busy_q ? 1u << kStatusBusy : 0u);
      break;
    case kRegFrameCount:
      rdata = in.frame_count;
      break;
    case kRegMalformedCount:
      rdata = malformed_count_q;
      break;
    case kRegDroppedRecords:
      rdata = dropped_records_q;
      break;
    case kRegExhaustedCount:
      rdata = exhausted_count_q;
      break;
    case kRegDroppedRegions:
      rdata = dropped_regions_q;
      break;
    case kRegRecordCount:
      rdata = record_count_q;
      break;
    case kRegCommand:
      rdata = 0;
      break;
    default:
      r_mapped = false;
  }

  // registers
  const bool aw_full_old = aw_full_q;
  const bool w_full_old = w_full_q;
  const bool bvalid_old = bvalid_q;
  const bool rvalid_old = rvalid_q;
  if (in.awvalid && !aw_full_old) {
    aw_full_q = true;
    aw_addr_q = in.awaddr;
  }
  if (in.wvalid && !w_full_old) {
    w_full_q = true;
    w_data_q = in.wdata;
    w_strb_q = in.wstrb;
  }
  if (do_write) {
    aw_full_q = false;
    w_full_q = false;
    bvalid_q = true;
    bresp_q = w_ok ? kRespOkay : kRespSlverr;
  } else if (bvalid_old && in.bready) {
    bvalid_q = false;
  }
  if (w_ok) {
    switch (waddr) {
      case kRegControl:
        cfg_enable_q = (d & 1u) != 0;
        cfg_mode_q = w_mode;
        break;
      case kRegWidth:
        cfg_width_q = d & kSizeMask;
        break;
      case kRegHeight:
        cfg_height_q = d & kSizeMask;
        break;
      case kRegThetaB:
        cfg_theta_b_q = d & kThetaBMask;
        break;
      case kRegThetaL:
        cfg_theta_l_q = d & kThetaLMask;
        break;
      default:
        break;
    }
  }
  if (in.arvalid && !rvalid_old) {
    rvalid_q = true;
    rdata_q = rdata;
    rresp_q = r_mapped ? kRespOkay : kRespSlverr;
  } else if (rvalid_old && in.rready) {
    rvalid_q = false;
  }
  // the write's effect on STATUS a clock later (RTL: the write decode does not reach status_q)
  status_q = status_now | status_set;
  status_w1c_q = w1c;
  status_set_q = status_set;
  status_rej_q = w_rejected;
  core_busy_q = in.core_busy;
  // the counters clear one clock after the write (from clear_q, as the RTL from clear_o)
  const bool clearing = clear_q;
  clear_q = w_clear;
  if (clearing) {
    malformed_count_q = dropped_records_q = exhausted_count_q = dropped_regions_q = 0;
    record_count_q = 0;
  } else {
    malformed_count_q += in.malformed ? 1u : 0u;
    dropped_records_q += in.rec_drop + (in.img_drop ? 1u : 0u) + (in.frame_drop ? 1u : 0u);
    exhausted_count_q +=
        (in.record_done && (in.record_flags & (1u << kFlagLabelsExhausted))) ? 1u : 0u;
    dropped_regions_q += in.region_drop;
    record_count_q += in.record_done ? 1u : 0u;
  }
}

}  // namespace blinkspot::model
