# Headless image of the workspace: Debian bookworm, the same install script as a bare
# machine, the workspace built in Release. Build and run it with docker/container.sh.
FROM debian:bookworm
COPY docker/install-deps.sh /tmp/install-deps.sh
RUN /tmp/install-deps.sh && rm -rf /var/lib/apt/lists/*
WORKDIR /workspace
COPY . /workspace
RUN colcon build --event-handlers console_cohesion-
ENV LP_NUM_THREADS=0
# Results of a run go to /results; mount a host folder there to keep them.
VOLUME ["/results"]
# The main job: the shipped policy on the paper's five tests, report, plots and clips.
CMD ["bash", "-c", ". install/setup.bash && orchestrator eval --out /results/suite-a2c-$(date +%Y%m%d-%H%M%S)"]
