# Every process of the default match on one host, reached on its own network address (the
# same as ./quadsoccer match, but started by run.sh or systemd and reachable from other
# machines: the viewer listens on the host's address).
name: one-host
match: deploy/matches/default.yaml
install_dir: /opt/quadsoccer
plan_dir: /etc/quadsoccer
hosts:
  - name: field
    address: 198.18.0.2
    interface: eth0
    processes: [sim, red, blue, monitor, viewer]
