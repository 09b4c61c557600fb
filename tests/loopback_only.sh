#!/bin/sh
# Runs a test in a network namespace of its own whose only interface is loopback, so that
# nothing it starts — roscore, the nodes, grasp teach, the browser — can listen on another
# interface. (roscpp's XML-RPC server binds every interface whatever ROS_IP says; xmlrpcpp has no
# option to bind one.) Where a namespace cannot be made (unshare needs CAP_SYS_ADMIN: root, or a
# container that allows it), the test runs in the host's, and says so.
#
# usage: loopback_only.sh COMMAND [ARG...]
if unshare --net true 2>/dev/null; then
  exec unshare --net sh -c 'ip link set lo up && exec "$@"' sh "$@"
fi
echo "loopback_only: cannot make a private network namespace here (unshare --net refused): running in the host's" >&2
exec "$@"
