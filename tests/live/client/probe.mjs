// A real client of the Foxglove WebSocket protocol (@foxglove/ws-protocol's FoxgloveClient
// over the `ws` package), driven by the Python tests through JSON lines:
//   node probe.mjs ws://127.0.0.1:PORT [subprotocol]
// stdin, one command per line:
//   {"cmd": "subscribe", "topics": ["/bearing_sim/preview/accel", ...]}
//   {"cmd": "unsubscribe", "topics": [...]}
//   {"cmd": "getParameters", "names": [...], "id": "..."}
//   {"cmd": "setParameters", "parameters": [{"name": ..., "value": ...}], "id": "..."}
//   {"cmd": "subscribeParameterUpdates", "names": [...]}
//   {"cmd": "call", "service": "/bearing_sim/pause", "request": {...}, "callId": 1}
//   {"cmd": "stall"}   stop reading the socket (a slow client); {"cmd": "close"}
// stdout, one event per line: {"event": "open" | "serverInfo" | "advertise" | "message" |
//   "parameterValues" | "status" | "serviceCallResponse" | "serviceCallFailure" | "close" |
//   "error", ...}; a message's JSON payload comes as its text, "raw" (probe.py parses it:
//   JavaScript's numbers would round a stamp in nanoseconds).
import wsProtocol from "@foxglove/ws-protocol";
import readline from "node:readline";
import WebSocket from "ws";

const { FoxgloveClient } = wsProtocol;
const [url, subprotocol = "foxglove.sdk.v1"] = process.argv.slice(2);
const ws = new WebSocket(url, [subprotocol]);
const client = new FoxgloveClient({ ws });
const channels = new Map(); // id -> channel
const byTopic = new Map(); // topic -> channel
const subs = new Map(); // subscription id -> topic
const subOf = new Map(); // topic -> subscription id
const services = new Map(); // name -> service
const decoder = new TextDecoder();

function emit(event, body = {}) {
  process.stdout.write(
    JSON.stringify({ event, ...body }, (_k, v) => (typeof v === "bigint" ? v.toString() : v)) +
      "\n",
  );
}

client.on("open", () => emit("open", { protocol: ws.protocol }));
client.on("error", (e) => emit("error", { message: String(e?.message ?? e) }));
client.on("close", (e) => {
  emit("close", { code: e?.code ?? null });
  process.exit(0);
});
client.on("serverInfo", (info) => emit("serverInfo", { info }));
client.on("status", (s) => emit("status", { status: s }));
client.on("advertise", (list) => {
  for (const c of list) {
    channels.set(c.id, c);
    byTopic.set(c.topic, c);
  }
  emit("advertise", { channels: list });
});
client.on("advertiseServices", (list) => {
  for (const s of list) services.set(s.name, s);
  emit("advertiseServices", { services: list });
});
client.on("message", ({ subscriptionId, timestamp, data }) => {
  const topic = subs.get(subscriptionId);
  const text = decoder.decode(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
  // the JSON text as it came: JavaScript's numbers would round the stamps in nanoseconds
  emit("message", { topic, logTime: timestamp, raw: text });
});
client.on("parameterValues", (p) => emit("parameterValues", p));
client.on("serviceCallResponse", (r) => {
  const text = decoder.decode(new Uint8Array(r.data.buffer, r.data.byteOffset, r.data.byteLength));
  emit("serviceCallResponse", { serviceId: r.serviceId, callId: r.callId, data: JSON.parse(text) });
});
client.on("serviceCallFailure", (f) => emit("serviceCallFailure", f));

const rl = readline.createInterface({ input: process.stdin });
rl.on("line", (line) => {
  const c = JSON.parse(line);
  if (c.cmd === "subscribe") {
    for (const t of c.topics) {
      const ch = byTopic.get(t);
      if (!ch) {
        emit("error", { message: `no channel ${t}` });
        continue;
      }
      const id = client.subscribe(ch.id);
      subs.set(id, t);
      subOf.set(t, id);
    }
    emit("subscribed", { topics: c.topics });
  } else if (c.cmd === "unsubscribe") {
    for (const t of c.topics) {
      if (subOf.has(t)) client.unsubscribe(subOf.get(t));
      subOf.delete(t);
    }
    emit("unsubscribed", { topics: c.topics });
  } else if (c.cmd === "getParameters") {
    client.getParameters(c.names ?? [], c.id);
  } else if (c.cmd === "setParameters") {
    client.setParameters(c.parameters, c.id);
  } else if (c.cmd === "subscribeParameterUpdates") {
    client.subscribeParameterUpdates(c.names);
  } else if (c.cmd === "call") {
    const s = services.get(c.service);
    if (!s) {
      emit("error", { message: `no service ${c.service}` });
      return;
    }
    client.sendServiceCallRequest({
      serviceId: s.id,
      callId: c.callId,
      encoding: "json",
      data: new DataView(new TextEncoder().encode(JSON.stringify(c.request)).buffer),
    });
  } else if (c.cmd === "stall") {
    ws._socket.pause(); // TCP backpressure: the server's queue for this client fills
    emit("stalled");
  } else if (c.cmd === "close") {
    client.close();
  }
});
rl.on("close", () => client.close());
