#include "daemon/uplink/receipt.h"

#include <openssl/sha.h>

#include <algorithm>
#include <array>
#include <utility>

namespace vt::daemon::uplink {
namespace {

constexpr size_t kMaxFhirIdLength = 64;

constexpr std::array<std::pair<ReceiptOutcome, std::string_view>, 5> kOutcomes = {{
    {ReceiptOutcome::kStored, "stored"},
    {ReceiptOutcome::kDuplicate, "duplicate"},
    {ReceiptOutcome::kRejected, "rejected"},
    {ReceiptOutcome::kUnreadable, "unreadable"},
    {ReceiptOutcome::kRejectedMessage, "rejected-message"},
}};

bool IsFhirId(std::string_view id) {
  return !id.empty() && id.size() <= kMaxFhirIdLength &&
         std::all_of(id.begin(), id.end(), [](char c) {
           return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                  c == '-' || c == '.';
         });
}

}  // namespace

std::string MessageDigest(std::string_view payload) {
  unsigned char digest[SHA256_DIGEST_LENGTH];
  SHA256(reinterpret_cast<const unsigned char*>(payload.data()), payload.size(), digest);
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(2 * SHA256_DIGEST_LENGTH);
  for (unsigned char byte : digest) {
    out.push_back(kHex[byte >> 4]);
    out.push_back(kHex[byte & 0xf]);
  }
  return out;
}

std::string ReceiptsTopic(const std::string& site_id, const std::string& unit_id) {
  return "vtherapist/" + site_id + "/" + unit_id + "/receipts";
}

std::string ReceiptText(const Receipt& receipt) {
  for (const auto& [outcome, name] : kOutcomes) {
    if (outcome == receipt.outcome) return std::string(name) + " " + receipt.resource_id;
  }
  return "";
}

std::optional<Receipt> ParseReceipt(std::string_view payload) {
  const size_t space = payload.find(' ');
  if (space == std::string_view::npos) return std::nullopt;
  const std::string_view name = payload.substr(0, space);
  const std::string_view id = payload.substr(space + 1);
  if (!IsFhirId(id)) return std::nullopt;
  for (const auto& [outcome, known] : kOutcomes) {
    if (known == name) return Receipt{outcome, std::string(id)};
  }
  return std::nullopt;
}

}  // namespace vt::daemon::uplink
