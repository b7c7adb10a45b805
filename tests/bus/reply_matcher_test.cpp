#include "bus/reply_matcher.hpp"

#include <catch2/catch.hpp>

using namespace slp;

TEST_CASE("a reply counts only when its address and seq are the outstanding request's", "[bus]") {
  ReplyMatcher matcher(41);
  const std::uint32_t seq = matcher.send(80);
  CHECK(seq == 41);
  CHECK(matcher.outstanding());
  CHECK_FALSE(matcher.accept(81, seq));      // another device
  CHECK_FALSE(matcher.accept(80, seq - 1));  // a late reply to the request before
  CHECK(matcher.accept(80, seq));
  CHECK_FALSE(matcher.outstanding());
  CHECK_FALSE(matcher.accept(80, seq));  // a duplicate
  CHECK(matcher.dropped() == 3);
}

TEST_CASE("a request given up drops its reply when it comes after all", "[bus]") {
  ReplyMatcher matcher;
  const std::uint32_t first = matcher.send(83);
  matcher.give_up();
  const std::uint32_t second = matcher.send(83);
  CHECK(second == first + 1);
  CHECK_FALSE(matcher.accept(83, first));
  CHECK(matcher.accept(83, second));
  CHECK(matcher.dropped() == 1);
}

TEST_CASE("sequence numbers wrap around without a gap", "[bus]") {
  ReplyMatcher matcher(0xFFFFFFFFu);
  CHECK(matcher.send(1) == 0xFFFFFFFFu);
  CHECK(matcher.send(1) == 0u);
}

TEST_CASE("a reply with a sequence number never sent is out of step, a late one is not", "[bus]") {
  ReplyMatcher matcher(0xFFFFFFF0u);
  const std::uint32_t first = matcher.send(83);
  matcher.give_up();
  const std::uint32_t second = matcher.send(83);
  CHECK_FALSE(matcher.accept(83, first));  // late
  CHECK(matcher.out_of_step() == 0);
  CHECK_FALSE(matcher.accept(83, second + 1000));  // never sent
  CHECK_FALSE(matcher.accept(80, second + 1000));  // another address: only dropped
  CHECK(matcher.out_of_step() == 1);
  CHECK(matcher.dropped() == 3);
  CHECK(matcher.accept(83, second));
  CHECK(matcher.sent(first));
  CHECK_FALSE(matcher.sent(second + 1));
}
