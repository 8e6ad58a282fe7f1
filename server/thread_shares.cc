#include "server/thread_shares.h"

#include <algorithm>
#include <cassert>

namespace icedem::server {

std::vector<size_t> share_threads(size_t cores, std::span<const size_t> wanted) {
  std::vector<size_t> given(wanted.size(), 1);
  size_t left = cores > wanted.size() ? cores - wanted.size() : 0;
  // One more each in turn: a round gives at least one thread, or none is wanted.
  bool gave = true;
  while (left > 0 && gave) {
    gave = false;
    for (size_t k = 0; k < wanted.size() && left > 0; ++k) {
      if (given[k] < wanted[k]) {
        ++given[k];
        --left;
        gave = true;
      }
    }
  }
  return given;
}

ThreadShares::ThreadShares(size_t cores) : cores_(std::max<size_t>(cores, 1)) {}

ThreadShares::Member::Member(Member&& other) noexcept : shares_(other.shares_), pool_(other.pool_) {
  other.shares_ = nullptr;
}

ThreadShares::Member::~Member() {
  if (shares_ != nullptr) shares_->leave(pool_);
}

ThreadShares::Member ThreadShares::join(ThreadPool* pool) {
  const std::lock_guard<std::mutex> lock(mutex_);
  pools_.push_back(pool);
  share_out();
  return Member(this, pool);
}

void ThreadShares::leave(ThreadPool* pool) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto it = std::find(pools_.begin(), pools_.end(), pool);
  assert(it != pools_.end());
  pools_.erase(it);
  share_out();
}

void ThreadShares::share_out() {
  std::vector<size_t> wanted(pools_.size());
  for (size_t k = 0; k < pools_.size(); ++k) wanted[k] = pools_[k]->size();
  const std::vector<size_t> given = share_threads(cores_, wanted);
  in_use_ = 0;
  for (size_t k = 0; k < pools_.size(); ++k) {
    pools_[k]->set_active(given[k]);
    in_use_ += given[k];
  }
}

size_t ThreadShares::threads_in_use() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return in_use_;
}

size_t ThreadShares::members() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return pools_.size();
}

}  // namespace icedem::server
