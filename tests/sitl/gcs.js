#!/usr/bin/env node
'use strict';
// A test ground station for the SITL tests: it judges a flight by the autopilot's own telemetry,
// over a link of its own (ArduPilot SITL's SERIAL1 on tcp 5762+10N, PX4's GCS port 18570+N), with
// node-mavlink, an implementation independent of the agent's codec. It logs the vehicle's state
// as JSON lines, and carries out commands appended to a file (switch mode, set a parameter).
//
// usage: node gcs.js --connect tcp://HOST:PORT|udpout://HOST:PORT --log FILE [--commands FILE]
//                    [--speedup-until-boot-s S]
//   --commands FILE  lines appended to FILE are carried out: "mode MAIN [SUB]" (DO_SET_MODE with
//                    custom main / sub mode), "param NAME VALUE" (PARAM_SET, float)
//   --speedup-until-boot-s S  ArduPilot: once the autopilot's boot time reaches S s, set SIM_SPEEDUP 1
// Log rows: {"kind":"state","wall","boot_s","mode","armed","alt","x","y","vx","vy","speed","yaw","landed","range","alt_rel",
// "target_speed"} at 10 Hz once telemetry flows (target_speed: the horizontal velocity of the autopilot's
// own setpoint, POSITION_TARGET_LOCAL_NED; null when none came in the last second, "nan" if not finite), and {"kind":"event","wall","event":...} for statustext, mode,
// armed/disarmed, ack, param and link events.
const dgram = require('dgram');
const fs = require('fs');
const net = require('net');
const path = require('path');
const M = path.join(__dirname, '../fake_autopilot/node_modules/node-mavlink');
const { MavLinkPacketSplitter, MavLinkPacketParser, MavLinkProtocolV2, minimal, common, ardupilotmega } = require(M);

function die(msg) { process.stderr.write(`gcs.js: ${msg}\n`); process.exit(2); }
const args = {};
for (let i = 2; i < process.argv.length; i += 2) {
  const k = process.argv[i];
  if (k === '--help' || k === '-h') { process.stdout.write(fs.readFileSync(__filename, 'utf8').split('\n').slice(2, 13).join('\n') + '\n'); process.exit(0); }
  if (!['--connect', '--log', '--commands', '--speedup-until-boot-s'].includes(k)) die(`unknown option '${k}'`);
  if (i + 1 >= process.argv.length) die(`${k} needs a value`);
  args[k] = process.argv[i + 1];
}
const url = /^(tcp|udpout):\/\/([^:]+):(\d+)$/.exec(args['--connect'] || '') || die('--connect tcp://HOST:PORT or udpout://HOST:PORT is required');
if (!args['--log']) die('--log FILE is required');
const speedupUntil = args['--speedup-until-boot-s'] !== undefined ? Number(args['--speedup-until-boot-s']) : null;

const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY, ...ardupilotmega.REGISTRY };
const out = fs.createWriteStream(args['--log'], { flags: 'a' });
const write = row => out.write(JSON.stringify({ wall: Date.now() / 1000, ...row }) + '\n');
const event = (name, extra) => write({ kind: 'event', event: name, ...extra });

const proto = new MavLinkProtocolV2(255, 190);
let seq = 0;
let sendBytes = () => {};
function send(msg) { sendBytes(proto.serialize(msg, seq++ & 255)); }

const v = { sysid: null, compid: null, mode: null, armed: null, boot_s: null, alt: null, x: null, y: null, vx: 0, vy: 0, yaw: 0, landed: null,
            range: null, alt_rel: null, target_speed: null, target_at: null };
let slowed = false;

function command(id, params) {
  const c = new common.CommandLong();
  c.targetSystem = v.sysid; c.targetComponent = v.compid; c.command = id;
  [c._param1, c._param2, c._param3, c._param4, c._param5, c._param6, c._param7] = [...params, 0, 0, 0, 0, 0, 0, 0].slice(0, 7);
  send(c);
}
function setParam(name, value) {
  const p = new common.ParamSet();
  p.targetSystem = v.sysid; p.targetComponent = v.compid; p.paramId = name; p.paramValue = value; p.paramType = 9; // REAL32
  send(p);
  event('param_set', { name, value });
}
function askStreams() {
  for (const [id, hz] of [[32, 20], [30, 10], [245, 5], [1, 1], [132, 10], [141, 10], [85, 20]]) command(511, [id, 1e6 / hz]);
}

function take(p) {
  const clazz = REGISTRY[p.header.msgid];
  if (!clazz) return;
  const m = p.protocol.data(p.payload, clazz);
  if (p.header.msgid === 0) {
    if (m.autopilot === 8) return; // a ground station or companion computer, not the autopilot
    if (v.sysid === null) { v.sysid = p.header.sysid; v.compid = p.header.compid; event('found', { sysid: v.sysid }); askStreams(); }
    if (p.header.sysid !== v.sysid || p.header.compid !== v.compid) return;
    const armed = (m.baseMode & 0x80) !== 0;
    if (m.customMode !== v.mode) event('mode', { from: v.mode, to: m.customMode });
    if (armed !== v.armed) event(armed ? 'armed' : 'disarmed', {});
    v.mode = m.customMode; v.armed = armed;
    return;
  }
  if (p.header.sysid !== v.sysid) return;
  switch (p.header.msgid) {
    case 30: v.yaw = m.yaw; v.boot_s = m.timeBootMs / 1000; break;
    case 32: v.alt = -m.z; v.x = m.x; v.y = m.y; v.vx = m.vx; v.vy = m.vy; v.boot_s = m.timeBootMs / 1000; break;
    case 245: v.landed = m.landedState; break;
    case 132: if (m.orientation === 25) v.range = m.currentDistance / 100; break;
    case 141: v.alt_rel = m.altitudeRelative; break;
    case 85: v.target_speed = Math.hypot(m.vx, m.vy); v.target_at = Date.now(); break;
    case 77: if (m.targetSystem === 255 || m.targetSystem === 0) event('ack', { command: m.command, result: m.result }); break;
    case 253: event('statustext', { severity: m.severity, text: String(m.text).replace(/\0.*$/, '') }); break;
    case 22: event('param', { name: String(m.paramId).replace(/\0.*$/, ''), value: m.paramValue }); break;
  }
  if (speedupUntil !== null && !slowed && v.boot_s !== null && v.boot_s >= speedupUntil) {
    slowed = true;
    setParam('SIM_SPEEDUP', 1);
  }
}

const parser = new MavLinkPacketParser();
parser.on('data', p => { try { take(p); } catch (e) { /* a message node-mavlink cannot decode */ } });
const [, scheme, host, port] = url;
if (scheme === 'tcp') {
  let splitter = null;
  const connect = () => {
    const s = net.connect(Number(port), host);
    s.on('connect', () => {
      event('link', { state: 'connected' });
      splitter = new MavLinkPacketSplitter();
      splitter.on('data', c => parser.write(c));
      sendBytes = b => s.write(b);
    });
    s.on('data', d => splitter && splitter.write(d));
    s.on('error', () => {});
    s.on('close', () => { sendBytes = () => {}; event('link', { state: 'closed' }); setTimeout(connect, 1000); });
  };
  connect();
} else {
  const sock = dgram.createSocket('udp4');
  sock.on('message', buf => { const sp = new MavLinkPacketSplitter(); sp.on('data', c => parser.write(c)); sp.end(buf); });
  sock.bind(0, '127.0.0.1');
  sendBytes = b => sock.send(b, Number(port), host);
}

setInterval(() => {
  const hb = new minimal.Heartbeat();
  hb.type = 6; hb.autopilot = 8; hb.baseMode = 0; hb.customMode = 0; hb.systemStatus = 4; hb.mavlinkVersion = 3;
  send(hb);
  if (v.sysid !== null && v.alt === null) askStreams(); // until the telemetry flows
}, 1000);
// The setpoint's speed if it came within the last second ("nan" if not finite), else null.
function targetSpeedNow() {
  if (v.target_at === null || Date.now() - v.target_at > 1000) return null;
  return Number.isFinite(v.target_speed) ? v.target_speed : 'nan';
}
setInterval(() => {
  if (v.alt === null) return;
  write({ kind: 'state', boot_s: v.boot_s, mode: v.mode, armed: v.armed, alt: v.alt, x: v.x, y: v.y, vx: v.vx, vy: v.vy,
          speed: Math.hypot(v.vx, v.vy), yaw: v.yaw, landed: v.landed, range: v.range, alt_rel: v.alt_rel,
          target_speed: targetSpeedNow() });
}, 100);

if (args['--commands']) {
  let done = 0;
  setInterval(() => {
    let lines;
    try { lines = fs.readFileSync(args['--commands'], 'utf8').split('\n').filter(l => l.trim()); } catch (_) { return; }
    for (; done < lines.length; done++) {
      const [verb, a, b] = lines[done].trim().split(/\s+/);
      if (verb === 'mode') { command(176, [1, Number(a), Number(b || 0)]); event('mode_asked', { main: Number(a), sub: Number(b || 0) }); }
      else if (verb === 'param') setParam(a, Number(b));
      else event('bad_command', { line: lines[done] });
    }
  }, 100);
}
process.on('SIGTERM', () => process.exit(0));
process.on('SIGINT', () => process.exit(0));
