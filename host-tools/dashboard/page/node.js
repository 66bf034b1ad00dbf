// The calibration node over CAN (`rths node`, or a target's XCP slave): watch one by its
// interface (POST /api/node/watch) and show its newest state, which the server reads every
// second as `rths status` does (host-tools/dashboard/node_watcher.hpp). Uses dashboard.js's api().
"use strict";

const NodeView = (() => {
  const byId = (id) => document.getElementById(id);

  function show(state) {
    window.rthsNode = state;
    byId("node-watching").textContent = state.watching ? `watching ${state.interface}` : "not watching";
    byId("node-error").textContent = state.error || "";
    const n = state.node;
    const rows = {
      "node-name": n && `${n.node} (A2L ${n.a2l})`,
      "node-active": n && `crc ${n.active_crc32}, ${n.active_strategy}, design_id ${n.active_design_id}, layout ${n.active_layout_version}`,
      "node-running": n && (n.test_running ? "yes" : "no"),
      "node-activations": n && `${n.activations} (last: ${n.last_activation_status})`,
      "node-boot": n && n.boot_source,
      "node-calibration": n && (n.calibration_locked ? "locked" : "unlocked"),
      "node-age": state.last_answer_age_s === null || state.last_answer_age_s === undefined
        ? null : `${state.last_answer_age_s.toFixed(1)} s ago (${state.reads} reads, ${state.failures} failed, ${state.deferred} deferred)`,
    };
    for (const [id, value] of Object.entries(rows)) byId(id).textContent = value || "—";
  }

  async function watch() {
    const field = byId("node-iface");
    field.classList.remove("invalid");
    byId("node-iface-error").textContent = "";
    const answer = await api("POST", "/api/node/watch", {iface: field.value.trim()});
    if (answer.status !== 202) {
      const errors = answer.json.errors || [{message: answer.json.error || `HTTP ${answer.status}`}];
      byId("node-iface-error").textContent = errors.map((e) => e.message).join("; ");
      field.classList.add("invalid");
      return;
    }
    show(answer.json);
  }

  async function poll() {
    try {
      const response = await fetch("/api/node/status");
      if (response.ok) show(await response.json());
    } catch (e) {
      // the server is gone (stopped): the next poll says so again
    }
  }

  function wire() {
    byId("node-watch").addEventListener("click", watch);
    byId("node-stop").addEventListener("click", async () => show((await api("POST", "/api/node/stop", {})).json));
    poll();
    setInterval(poll, 1000);
  }

  return {wire};
})();

NodeView.wire();
