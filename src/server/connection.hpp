// SPDX-License-Identifier: MIT
#pragma once
// The network side (Boost.Beast): the listener, HTTP connections and WebSockets. Work
// that takes longer than parsing runs on the worker pool, never on the network threads.
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/thread_pool.hpp>
#include <memory>

#include "hub.hpp"

namespace volsig::server::detail {

// Accepts connections on an endpoint and serves each (HTTP, upgraded to a WebSocket on
// /api/ws).
void start_listener(boost::asio::io_context& ioc, boost::asio::ip::tcp::acceptor& acceptor, Hub& hub,
                    boost::asio::thread_pool& workers);

}  // namespace volsig::server::detail
