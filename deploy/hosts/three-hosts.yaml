# One match across three hosts: the simulator on a, the red team on b, the blue team and
# the monitor on c (the layout the three-host test builds from network namespaces).
# ./quadsoccer deploy plan deploy/hosts/three-hosts.yaml writes plans/three-hosts/{a,b,c}/.
name: three-hosts
match: deploy/matches/default.yaml   # read where the plan is made
install_dir: /opt/quadsoccer          # the project, built, on every host
plan_dir: /etc/quadsoccer             # each host's plan folder is copied here
secure: ""                            # or the folder of ./quadsoccer secure init, on every host
start_timeout_s: 120                  # s wall the simulator waits for every process
hosts:
  - name: a
    address: 198.18.0.2
    interface: eth0
    processes: [sim]
  - name: b
    address: 198.18.0.3
    interface: eth0
    processes: [red]
  - name: c
    address: 198.18.0.4
    interface: eth0
    processes: [blue, monitor]
