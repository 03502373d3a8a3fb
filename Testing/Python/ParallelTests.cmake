# ParaView's own distributed engine (issue 6): the plugin on a pvserver, driven by a
# pvpython client. The server renders, so the test runs under a private Xvfb.
infofusion_add_pvpython_test(ClientServer test_client_server.py RENDERING TIMEOUT 300)
