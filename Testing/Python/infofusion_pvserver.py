"""A local pvserver for the client-server tests (test_client_server.py and the install
test's driver, Testing/Install/run_install_test.py): a free port, the server started and
waited for until it listens, and stopped. Plain Python (no ParaView module), so that the
install test's driver, run by python3, uses it too. Not a test by itself."""
import socket
import subprocess
import time


def free_port():
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return s.getsockname()[1]


def start_pvserver(command, port, log, seconds=60, **popen):
    """Starts `command`, a pvserver listening on `port`, its output going to the open file
    `log` (further subprocess.Popen arguments in `popen`), and waits up to `seconds` for
    the port to take a connection. Returns (server, listening); not listening, the server
    has exited or is still starting."""
    server = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, **popen)
    deadline = time.time() + seconds
    while time.time() < deadline and server.poll() is None:
        try:
            with socket.create_connection(("localhost", port), timeout=1):
                return server, True
        except OSError:
            time.sleep(0.2)
    return server, False


def stop_pvserver(server):
    """Terminates the server if it runs, and kills it when it has not exited in 20 s."""
    if server.poll() is None:
        server.terminate()
        try:
            server.wait(timeout=20)
        except subprocess.TimeoutExpired:
            server.kill()
