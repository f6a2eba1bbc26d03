// The hub's receipts as the uplink reads them (daemon/uplink/receipt.h): each outcome and id both
// ways, the digest that names a message whose id could not be read, and anything else refused.
#include "daemon/uplink/receipt.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace vt::daemon::uplink {
namespace {

TEST(Receipt, IsTheOutcomeThenTheResourceId) {
  EXPECT_EQ(ReceiptsTopic("clinic-7", "unit-3"), "vtherapist/clinic-7/unit-3/receipts");
  for (ReceiptOutcome outcome : {ReceiptOutcome::kStored, ReceiptOutcome::kDuplicate,
                                 ReceiptOutcome::kRejected, ReceiptOutcome::kUnreadable}) {
    const Receipt receipt{outcome, "obs-0123456789abcdef0123456789abcdef"};
    const auto back = ParseReceipt(ReceiptText(receipt));
    ASSERT_TRUE(back) << ReceiptText(receipt);
    EXPECT_EQ(back->outcome, outcome);
    EXPECT_EQ(back->resource_id, receipt.resource_id);
  }
  EXPECT_EQ(ReceiptText({ReceiptOutcome::kDuplicate, "enc-1"}), "duplicate enc-1");
}

TEST(Receipt, AnUnreadableMessageIsNamedByTheSha256OfItsBytes) {
  // FIPS 180-2's example "abc"; the empty message's digest.
  EXPECT_EQ(MessageDigest("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(MessageDigest(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  const std::string digest = MessageDigest(std::string("{\"id\"\0", 6));
  const auto back = ParseReceipt("unreadable " + digest);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->outcome, ReceiptOutcome::kUnreadable);
  EXPECT_EQ(back->resource_id, digest);
}

TEST(Receipt, AnythingElseIsNotOne) {
  for (const std::string& text :
       std::vector<std::string>{"", "stored", "stored ", "kept obs-1", "stored obs-1 extra",
                                "stored obs/1", "Stored obs-1", "stored " + std::string(65, 'a')}) {
    EXPECT_FALSE(ParseReceipt(text)) << text;
  }
}

}  // namespace
}  // namespace vt::daemon::uplink
