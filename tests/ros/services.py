"""A ROS service call for the tests: the request sent again when no response came (a
response can be lost while the client's reader is still being matched on a loaded machine:
the server handled the request, the answer never arrived). The tests' requests are
idempotent (a parameter set to the same value, pause on, a stream reset)."""


def call(rclpy, node, client, request, timeout=10.0, attempts=3):
    """The response to ``request`` on ``client`` (spun on ``node``), or None after
    ``attempts`` tries of ``timeout`` seconds each."""
    for _ in range(attempts):
        future = client.call_async(request)
        rclpy.spin_until_future_complete(node, future, timeout_sec=timeout)
        if future.done() and future.result() is not None:
            return future.result()
        client.remove_pending_request(future)
    return None
