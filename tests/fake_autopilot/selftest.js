#!/usr/bin/env node
'use strict';
// Self-test of fake_autopilot.js: plays a simple offboard client with node-mavlink against the fake
// (spawned as a child process). One line per check; exit 0 when all pass, 1 on the first failure.

const crypto = require('crypto');
const dgram = require('dgram');
const fs = require('fs');
const net = require('net');
const os = require('os');
const path = require('path');
const { spawn, spawnSync } = require('child_process');
const {
  MavLinkPacketSplitter, MavLinkPacketParser, MavLinkProtocolV2, MavLinkPacketSignature, minimal, common, ardupilotmega,
} = require('node-mavlink');

const FAKE = path.join(__dirname, 'fake_autopilot.js');
const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY, 193: ardupilotmega.EkfStatusReport };
const ID = { HEARTBEAT: 0, SYS_STATUS: 1, ATTITUDE: 30, LOCAL_POSITION_NED: 32, DISTANCE_SENSOR: 132, ALTITUDE: 141, EKF_STATUS_REPORT: 193, EXTENDED_SYS_STATE: 245, STATUSTEXT: 253 };
const PREARM_BIT = 0x10000000;
const sleep = ms => new Promise(res => setTimeout(res, ms));
const T0 = Date.now();
const children = new Set();
let passed = 0;

function ok(msg) { passed++; console.log(`ok ${passed} - ${msg}`); }
class CheckFailed extends Error {}
function check(cond, msg) { if (!cond) throw new CheckFailed(msg); ok(msg); }

// ------------------------------------------------------------------ the fake as a child
function spawnFake(args) {
  const child = spawn(process.execPath, [FAKE, ...args], { stdio: ['ignore', 'pipe', 'pipe'] });
  children.add(child);
  child.lines = [];
  child.stderrText = '';
  let partial = '';
  child.stdout.on('data', d => {
    partial += d;
    const parts = partial.split('\n');
    partial = parts.pop();
    for (const l of parts) { try { child.lines.push(JSON.parse(l)); } catch (_) { child.lines.push({ raw: l }); } }
  });
  child.stderr.on('data', d => { child.stderrText += d; });
  child.exited = new Promise(res => child.on('exit', (code, signal) => { children.delete(child); res({ code, signal }); }));
  child.events = name => child.lines.filter(l => l.kind === 'event' && l.event === name);
  // the log line may come after the frame that the event caused: wait for it
  child.waitEvent = (name, pred = () => true, timeoutMs = 1000) => waitUntil(() => child.events(name).filter(pred).pop(), timeoutMs);
  return child;
}

async function stopFake(child, what) {
  child.kill('SIGTERM');
  const r = await Promise.race([child.exited, sleep(3000).then(() => null)]);
  check(r && r.code === 0, `${what}: SIGTERM -> exit 0${r ? '' : ' (timed out)'}`);
}

function readLog(file) {
  try {
    return fs.readFileSync(file, 'utf8').split('\n').filter(Boolean).map(l => JSON.parse(l));
  } catch (_) { return []; }
}

// ------------------------------------------------------------------ the client
// UDP by default; tcp: true connects to 127.0.0.1:fakePort instead (one splitter for the stream).
// key: sign everything sent (node-mavlink's sign(), link id 1, millisecond timestamps kept strictly
// increasing); verifyKey: accept only frames whose signature node-mavlink's matches(verifyKey) accepts.
class Client {
  constructor(fakePort = null, { key = null, verifyKey = null, tcp = false } = {}) {
    this.tcp = tcp;
    this.peer = fakePort ? { address: '127.0.0.1', port: fakePort } : null;
    this.proto = new MavLinkProtocolV2(255, 190);
    this.signedProto = new MavLinkProtocolV2(255, 190, MavLinkProtocolV2.IFLAG_SIGNED);
    this.key = key; this.verifyKey = verifyKey;
    this.seq = 0; this.lastSignMs = 0; this.txCount = 0;
    this.sent = {};                     // msgid -> last frame sent
    this.sig = { ok: 0, bad: 0, unsigned: 0, lastTs: -1, nonIncreasing: 0, linkIds: new Set() };
    this.datagrams = 0;
    this.hb = null; this.hbCount = 0;
    this.dist = null; this.lpos = null; this.alt = null; this.landed = null; this.sys = null; this.ekf = null;
    this.acks = [];
    this.texts = [];                    // {severity, text, t}, chunks put back together
    this.chunks = new Map();            // STATUSTEXT id -> {severity, parts}
    this.arrivals = {};                 // msgid -> [arrival ms]
    this.ekfFlagsSeen = new Set();
    this.stream = null;
    this.closed = false;
    this.parser = new MavLinkPacketParser();
    this.parser.on('data', p => this.onPacket(p));
    if (!tcp) {
      this.sock = dgram.createSocket('udp4');
      this.sock.on('message', (buf, rinfo) => {
        this.datagrams++;
        if (!this.peer) this.peer = { address: rinfo.address, port: rinfo.port };
        const splitter = new MavLinkPacketSplitter(); // one per datagram
        splitter.on('data', chunk => this.parser.write(chunk));
        splitter.end(buf);
      });
    }
  }

  bind() { return new Promise(res => this.sock.bind(0, '127.0.0.1', () => res(this.sock.address().port))); }

  connect() {
    return new Promise((res, rej) => {
      const s = net.connect(this.peer.port, '127.0.0.1');
      s.setNoDelay(true);
      const splitter = new MavLinkPacketSplitter(); // one for the whole byte stream
      splitter.on('data', chunk => this.parser.write(chunk));
      s.on('data', d => { this.datagrams++; splitter.write(d); });
      s.on('close', () => { this.closed = true; });
      s.on('error', () => {});
      s.once('connect', () => res());
      s.once('error', rej);
      this.tsock = s;
    });
  }

  write(b) {
    if (this.tcp) { if (this.tsock && !this.tsock.destroyed) this.tsock.write(b); } else if (this.peer) this.sock.send(b, this.peer.port, this.peer.address, () => {});
  }

  close() {
    this.stopStream(); clearInterval(this.hbTimer);
    try { if (this.tcp) this.tsock.destroy(); else this.sock.close(); } catch (_) { /* closed */ }
  }

  onPacket(p) {
    if (!(p.protocol instanceof MavLinkProtocolV2) || p.header.sysid !== 1) return;
    if (this.verifyKey) {
      if (!p.signature || !(p.header.incompatibilityFlags & MavLinkProtocolV2.IFLAG_SIGNED)) { this.sig.unsigned++; return; }
      if (!p.signature.matches(this.verifyKey)) { this.sig.bad++; return; }
      this.sig.ok++;
      if (p.signature.timestamp <= this.sig.lastTs) this.sig.nonIncreasing++;
      this.sig.lastTs = p.signature.timestamp;
      this.sig.linkIds.add(p.signature.linkId);
    }
    const clazz = REGISTRY[p.header.msgid];
    if (!clazz) return;
    const m = p.protocol.data(p.payload, clazz);
    const t = Date.now();
    (this.arrivals[p.header.msgid] ||= []).push(t);
    switch (p.header.msgid) {
      case minimal.Heartbeat.MSG_ID: this.hb = { ...m, t }; this.hbCount++; break;
      case common.SysStatus.MSG_ID: this.sys = { ...m, t }; break;
      case common.DistanceSensor.MSG_ID: this.dist = m; break;
      case common.LocalPositionNed.MSG_ID: this.lpos = m; break;
      case common.Altitude.MSG_ID: this.alt = m; break;
      case common.ExtendedSysState.MSG_ID: this.landed = m.landedState; break;
      case ID.EKF_STATUS_REPORT: this.ekf = { ...m, t }; this.ekfFlagsSeen.add(m.flags); break;
      case common.CommandAck.MSG_ID: this.acks.push({ command: m.command, result: m.result, t }); break;
      case common.StatusText.MSG_ID: {
        if (!m.id) { this.texts.push({ severity: m.severity, text: m.text, t }); break; }
        const c = this.chunks.get(m.id) || { severity: m.severity, parts: [] };
        c.parts[m.chunkSeq] = m.text;
        this.chunks.set(m.id, c);
        if (m.text.length < 50) { this.chunks.delete(m.id); this.texts.push({ severity: c.severity, text: c.parts.join(''), t, chunks: c.parts.length }); }
        break;
      }
      default: break;
    }
  }

  frame(msg, proto = this.proto, key = this.key) {
    let b = (key ? this.signedProto : proto).serialize(msg, this.seq);
    this.seq = (this.seq + 1) & 255;
    if (key) {
      this.lastSignMs = Math.max(Date.now(), this.lastSignMs + 1);
      b = this.signedProto.sign(b, 1, key, this.lastSignMs);
    }
    this.sent[msg.constructor.MSG_ID] = b;
    this.txCount++;
    return b;
  }

  tx(msg, proto = this.proto, key = this.key) {
    const b = this.frame(msg, proto, key);
    this.write(b);
    return Promise.resolve(b.length);
  }

  startHeartbeat() {
    const beat = () => {
      const hb = new minimal.Heartbeat();
      hb.type = 6; hb.autopilot = 8; hb.baseMode = 0; hb.customMode = 0; hb.systemStatus = 4; hb.mavlinkVersion = 3;
      this.tx(hb);
    };
    beat();
    this.hbTimer = setInterval(beat, 1000);
  }

  async waitAck(command, n, timeoutMs = 1500) {
    const a = await waitUntil(() => this.acks.slice(n).find(x => x.command === command), timeoutMs);
    if (!a) throw new CheckFailed(`no COMMAND_ACK for command ${command} within ${timeoutMs} ms`);
    return a.result;
  }

  async command(cmd, timeoutMs = 1500, key = this.key) {
    cmd.targetSystem = 1; cmd.targetComponent = 1;
    const n = this.acks.length;
    await this.tx(cmd, this.proto, key);
    return this.waitAck(cmd.command, n, timeoutMs);
  }

  setMode(custom) { const c = new common.DoSetModeCommand(); c.mode = 1; c.customMode = custom; return this.command(c); }
  arm(on = true, key = this.key) { const c = new common.ComponentArmDisarmCommand(); c.arm = on ? 1 : 0; return this.command(c, 1500, key); }
  interval(msgid, us, key = this.key) {
    const c = new common.SetMessageIntervalCommand(); c.messageId = msgid; c.interval = us;
    return this.command(c, 1500, key);
  }
  async setModeMsg(custom) { // SET_MODE (ArduPilot acks it as command 11)
    const sm = new common.SetMode(); sm.targetSystem = 1; sm.baseMode = 1; sm.customMode = custom;
    const n = this.acks.length;
    await this.tx(sm);
    return this.waitAck(11, n);
  }

  // a STATUSTEXT received after index `from` whose text matches
  waitText(re, timeoutMs = 1000, from = 0) { return waitUntil(() => this.texts.slice(from).find(x => re.test(x.text)), timeoutMs); }
  count(msgid, sinceMs = 0) { return (this.arrivals[msgid] || []).filter(t => t >= sinceMs).length; }
  msgids() { return Object.keys(this.arrivals).map(Number).sort((a, b) => a - b); }

  startStream(vx, vy, vz, yawRate = 0, frame = 8, hz = 10) {
    this.stopStream();
    const once = () => {
      const sp = new common.SetPositionTargetLocalNed();
      sp.timeBootMs = (Date.now() - T0) >>> 0;
      sp.targetSystem = 1; sp.targetComponent = 1; sp.coordinateFrame = frame; sp.typeMask = 0x05C7;
      sp.vx = vx; sp.vy = vy; sp.vz = vz; sp.yawRate = yawRate;
      this.tx(sp);
    };
    once();
    this.stream = setInterval(once, 1000 / hz);
  }

  stopStream() { if (this.stream) clearInterval(this.stream); this.stream = null; }

  async nextHeartbeat(timeoutMs = 2000) {
    const n = this.hbCount;
    if (!await waitUntil(() => this.hbCount > n, timeoutMs)) throw new CheckFailed(`no HEARTBEAT within ${timeoutMs} ms`);
    return this.hb;
  }
}

async function waitUntil(pred, timeoutMs, stepMs = 10) {
  const end = Date.now() + timeoutMs;
  for (;;) {
    const v = pred();
    if (v) return v;
    if (Date.now() >= end) return null;
    await sleep(stepMs);
  }
}

const px4Main = hb => (hb.customMode >>> 16) & 0xff;
const armedHb = hb => (hb.baseMode & 0x80) !== 0;
const hex = v => `0x${(v >>> 0).toString(16)}`;

function freePort(kind = 'udp') {
  return new Promise(res => {
    if (kind === 'tcp') {
      const s = net.createServer();
      s.listen(0, '127.0.0.1', () => { const p = s.address().port; s.close(() => res(p)); });
      return;
    }
    const s = dgram.createSocket('udp4');
    s.bind(0, '127.0.0.1', () => { const p = s.address().port; s.close(() => res(p)); });
  });
}

// unknown message id (no CRC_EXTRA known) and a frame that is not a valid packet at all
function junkFrames() {
  const unknown = Buffer.from([0xfd, 4, 0, 0, 7, 42, 1, 0xde, 0xbc, 0x0a, 1, 2, 3, 4, 0x12, 0x34]);
  const garbage = Buffer.from([0xfd, 0xff, 0x00, 0x13, 0x37]);
  return [unknown, garbage];
}

// measured rate (Hz) of msgid over [fromMs, toMs)
function rateOf(cl, msgid, fromMs, toMs) {
  return (cl.arrivals[msgid] || []).filter(t => t >= fromMs && t < toMs).length / ((toMs - fromMs) / 1000);
}

// ------------------------------------------------------------------ scenarios
async function cliChecks() {
  const oneLine = r => r.status === 2 && r.stderr.trim().split('\n').length === 1 && r.stdout === '';
  const run = args => spawnSync(process.execPath, [FAKE, ...args], { encoding: 'utf8', timeout: 5000 });
  const bad = run(['--profile', 'inav', '--listen', '14540']);
  check(oneLine(bad), `cli: bad --profile -> exit 2 with one line (${bad.stderr.trim()})`);
  const none = run(['--profile', 'px4']);
  check(oneLine(none), 'cli: missing --connect/--listen/--tcp-listen -> exit 2 with one line');
  const two = run(['--profile', 'px4', '--listen', '14540', '--tcp-listen', '5760']);
  check(oneLine(two), `cli: --listen with --tcp-listen -> exit 2 with one line (${two.stderr.trim()})`);
  const neg = run(['--profile', 'ardupilot', '--tcp-listen', '5760', '--ready-after-s', '-1']);
  check(oneLine(neg), `cli: --ready-after-s -1 -> exit 2 with one line (${neg.stderr.trim()})`);
  const unk = run(['--profile', 'px4', '--listen', '14540', '--stream-rate', '5']);
  check(oneLine(unk), `cli: unknown option -> exit 2 with one line (${unk.stderr.trim()})`);
  const help = run(['--help']);
  check(help.status === 0 && ['--profile', '--tcp-listen', '--ready-after-s', '--prearm-fail', '--stop-streams-after-s', '--rate-hz']
    .every(o => help.stdout.includes(o)), 'cli: --help prints usage with the new options, exit 0');
}

async function px4Scenario() {
  const cl = new Client();
  const port = await cl.bind();
  const READY = 4;
  const fake = spawnFake(['--profile', 'px4', '--connect', `127.0.0.1:${port}`, '--ready-after-s', String(READY), '--deny-arm', '1']);
  try {
    cl.startHeartbeat();
    let hb = await cl.nextHeartbeat(3000);
    check(hb.autopilot === 12 && hb.type === 2 && px4Main(hb) === 3 && !armedHb(hb) && hb.systemStatus === 3,
      `px4: heartbeat autopilot=12 type=2 main mode POSCTL(3), disarmed (custom_mode=0x${hb.customMode.toString(16)})`);
    await sleep(1200);
    check(cl.msgids().join() === '0' && cl.hbCount >= 2,
      `px4: nothing but HEARTBEAT before any stream is asked (${cl.hbCount} heartbeats, msgids ${cl.msgids().join()})`);

    // things to ignore: unknown message id, garbage, another system's traffic, commands for another system
    for (const b of junkFrames()) cl.write(b);
    const other = new MavLinkProtocolV2(7, 1);
    const hb7 = new minimal.Heartbeat(); hb7.type = 2; hb7.autopilot = 12; hb7.mavlinkVersion = 3;
    await cl.tx(hb7, other);
    const armOther = new common.ComponentArmDisarmCommand(); armOther.arm = 1; armOther.targetSystem = 7;
    const nAcks = cl.acks.length;
    await cl.tx(armOther);
    await sleep(300);
    check(cl.acks.length === nAcks && !armedHb(cl.hb) && fake.exitCode === null,
      'px4: ignores unknown msg id, garbage, other systems and commands for sysid 7 (no ACK, still alive)');

    let nt = cl.texts.length;
    let res = await cl.arm(true);
    let txt = await cl.waitText(/^Arming denied: Resolve system health failures first$/, 1000, nt);
    check(res === 1 && txt && txt.severity === 4, `px4: arm before ready -> ACK ${res} (TEMPORARILY_REJECTED) + STATUSTEXT sev ${txt && txt.severity} "${txt && txt.text}"`);

    res = await cl.interval(ID.SYS_STATUS, 200000);
    const sys = await waitUntil(() => cl.sys, 1000);
    check(res === 0 && sys && !(sys.onboardControlSensorsHealth & PREARM_BIT) && !(sys.onboardControlSensorsPresent & PREARM_BIT)
      && !(sys.onboardControlSensorsEnabled & PREARM_BIT) && (sys.onboardControlSensorsHealth & 0x1),
      `px4: SYS_STATUS asked (ACK ${res}); before ready bit 28 clear in health (${hex(sys && sys.onboardControlSensorsHealth)}) and never in present/enabled`);

    nt = cl.texts.length;
    res = await cl.setMode(6);
    txt = await cl.waitText(/^Switching to Offboard is currently not available$/, 1000, nt);
    check(res === 1 && txt, `px4: OFFBOARD before any setpoint (and before ready) refused: ACK ${res} + STATUSTEXT "${txt && txt.text}"`);
    hb = await cl.nextHeartbeat();
    check(px4Main(hb) === 3, 'px4: heartbeat still POSCTL after the refusal');

    cl.startStream(0, 0, -0.5);
    await sleep(600);
    const nRef = fake.events('refused').length;
    res = await cl.setMode(6);
    const why = await fake.waitEvent('refused', e => fake.events('refused').indexOf(e) >= nRef);
    check(res === 1 && why && why.command === 176 && why.reason === 'not_ready',
      `px4: OFFBOARD with 10 Hz setpoints but before ready refused (ACK ${res}, refused reason ${why && why.reason})`);

    // streams: each at its own interval; ids the fake cannot stream are denied
    const asks = [[ID.ATTITUDE, 20000, 0], [ID.LOCAL_POSITION_NED, 0, 0], [ID.DISTANCE_SENSOR, 100000, 0],
      [ID.ALTITUDE, 200000, 0], [ID.EXTENDED_SYS_STATE, 200000, 0], [ID.EKF_STATUS_REPORT, 100000, 2], [24, 100000, 2], [ID.ATTITUDE, -5, 2]];
    const got = [];
    for (const [id, us] of asks) got.push(await cl.interval(id, us));
    check(asks.every(([, , want], i) => got[i] === want),
      `px4: SET_MESSAGE_INTERVAL acks ${asks.map(([id, us], i) => `${id}@${us}->${got[i]}`).join(' ')} (193, 24 and interval -5 denied with 2)`);
    const tA = Date.now() + 100;
    await sleep(1600);
    const tB = Date.now();
    const rates = { att: rateOf(cl, 30, tA, tB), lpos: rateOf(cl, 32, tA, tB), ds: rateOf(cl, 132, tA, tB), alt: rateOf(cl, 141, tA, tB), es: rateOf(cl, 245, tA, tB), sys: rateOf(cl, 1, tA, tB) };
    const near = (v, want) => Math.abs(v - want) <= Math.max(1.5, 0.2 * want);
    check(near(rates.att, 50) && near(rates.lpos, 20) && near(rates.ds, 10) && near(rates.alt, 5) && near(rates.es, 5) && near(rates.sys, 5)
      && cl.count(193) === 0, `px4: streams at the asked rates: ATTITUDE ${rates.att.toFixed(1)}/50, LOCAL_POSITION_NED ${rates.lpos.toFixed(1)}/20 (default = --rate-hz),`
      + ` DISTANCE_SENSOR ${rates.ds.toFixed(1)}/10, ALTITUDE ${rates.alt.toFixed(1)}/5, EXTENDED_SYS_STATE ${rates.es.toFixed(1)}/5, SYS_STATUS ${rates.sys.toFixed(1)}/5 Hz`);

    const healthy = await waitUntil(() => cl.sys && (cl.sys.onboardControlSensorsHealth & PREARM_BIT) && cl.sys, 3000);
    await fake.waitEvent('ready', e => e.what === 'position');
    const rdy = fake.events('ready');
    const started = fake.events('started')[0];
    const relT = e => e.t - started.t;
    check(healthy && !(healthy.onboardControlSensorsPresent & PREARM_BIT) && !(healthy.onboardControlSensorsEnabled & PREARM_BIT)
      && rdy.length === 2 && rdy[0].what === 'prearm' && rdy[1].what === 'position' && Math.abs(relT(rdy[0]) - READY) < 0.2
      && Math.abs(rdy[1].t - rdy[0].t) < 0.05,
      `px4: pre-arm bit 28 healthy at ready (${rdy.map(e => `${e.what} at ${relT(e).toFixed(2)} s`).join(', ')}), still not in present/enabled`);
    txt = await cl.waitText(/^Ready for takeoff!$/, 1000);
    check(txt, 'px4: STATUSTEXT "Ready for takeoff!" once ready');

    res = await cl.setMode(6);
    check(res === 0, `px4: OFFBOARD after ready with 10 Hz setpoints accepted (ACK result ${res})`);
    hb = await waitUntil(() => cl.hb && px4Main(cl.hb) === 6 && cl.hb, 1500);
    check(hb, 'px4: heartbeat main mode OFFBOARD(6)');

    const nRef2 = fake.events('refused').length;
    res = await cl.arm(true);
    const deny = await fake.waitEvent('refused', e => fake.events('refused').indexOf(e) >= nRef2);
    check(res === 1 && deny && deny.reason === 'deny_arm', `px4: --deny-arm 1 counts only once ready: first arm after ready refused (ACK ${res}, reason ${deny.reason})`);
    res = await cl.arm(true, crypto.randomBytes(32)); // no --signing-key: signed frames are taken unchecked
    check(res === 0, `px4: arm (signed with some random key, fake has no key) accepted (ACK result ${res})`);
    hb = await waitUntil(() => cl.hb && armedHb(cl.hb) && cl.hb, 1500);
    check(hb && hb.systemStatus === 4, 'px4: heartbeat armed (base_mode 0x80), system_status ACTIVE');

    const t0 = Date.now();
    const sawTakeoff = await waitUntil(() => cl.landed === 3, 1000);
    check(sawTakeoff, 'px4: EXTENDED_SYS_STATE landed_state TAKEOFF(3) while leaving the ground');
    const d = await waitUntil(() => cl.dist && cl.dist.currentDistance >= 150 && cl.dist, 8000);
    check(d && d.orientation === 25 && d.maxDistance === 4000,
      `px4: climbed to DISTANCE_SENSOR ${d ? d.currentDistance : '?'} cm in ${((Date.now() - t0) / 1000).toFixed(1)} s`);
    check(cl.lpos && cl.lpos.z < -1.4 && Math.abs(cl.lpos.vz + 0.5) < 0.05 && cl.landed === 2 && cl.alt.altitudeRelative > 1.4,
      `px4: LOCAL_POSITION_NED z=${cl.lpos && cl.lpos.z.toFixed(2)} vz=${cl.lpos && cl.lpos.vz.toFixed(2)}, ALTITUDE ${cl.alt && cl.alt.altitudeRelative.toFixed(2)}, landed_state=${cl.landed}`);

    nt = cl.texts.length;
    res = await cl.arm(false);
    txt = await cl.waitText(/^Disarming denied: not landed$/, 1000, nt);
    check(res === 4 && txt && armedHb(await cl.nextHeartbeat()), `px4: disarm in the air refused (ACK ${res} + "${txt && txt.text}"), still armed`);

    cl.stopStream();
    const tStop = Date.now();
    hb = await waitUntil(() => cl.hb && cl.hb.t > tStop && px4Main(cl.hb) !== 6 && cl.hb, 2500);
    const dt = (Date.now() - tStop) / 1000;
    check(hb && px4Main(hb) === 3 && dt <= 1.7,
      `px4: setpoint stream stopped -> heartbeat back to POSCTL after ${dt.toFixed(2)} s (0.5 s loss + <= 1 s heartbeat period)`);
    check(fake.events('offboard_lost').length, 'px4: log has an offboard_lost event');
    await sleep(200);
    check(Math.abs(cl.lpos.vz) < 1e-6 && cl.lpos.z < -1.4, 'px4: holds position in POSCTL (vz 0)');

    res = await cl.interval(ID.ATTITUDE, -1);
    await sleep(150);
    const tS = Date.now();
    await sleep(500);
    check(res === 0 && cl.count(30, tS) === 0 && cl.count(32, tS) >= 8, `px4: ATTITUDE stopped by interval -1 (ACK ${res}), LOCAL_POSITION_NED goes on`);
    const ev = fake.events('stream');
    const st = fake.lines.filter(l => l.kind === 'state').pop();
    check(ev.length === 10 && ev.some(e => e.msgid === 193 && e.result === 2) && ev.some(e => e.msgid === 32 && e.interval_us === 0 && e.effective_us === 50000)
      && fake.events('statustext').length >= 4 && st && st.mode === 'POSCTL' && st.armed === true && st.setpoints > 40,
      `px4: log has ${ev.length} stream events, statustext events, state line ${JSON.stringify(st)}`);
  } finally {
    cl.close();
  }
  await stopFake(fake, 'px4');
}

async function ardupilotScenario() {
  const cl = new Client();
  const port = await cl.bind();
  const READY = 3;
  const fake = spawnFake(['--profile', 'ardupilot', '--connect', `127.0.0.1:${port}`, '--ready-after-s', String(READY)]);
  try {
    let hb = await cl.nextHeartbeat(3000); // not talking yet: the fake has not heard a client
    check(hb.autopilot === 3 && hb.type === 2 && hb.customMode === 0 && !armedHb(hb),
      'ardupilot: heartbeat autopilot=3 type=2 mode STABILIZE(0), disarmed');
    await waitUntil(() => fake.events('statustext').length > 0, 1500);
    await sleep(100);
    const dropped = fake.events('statustext')[0];
    check(cl.msgids().join() === '0' && dropped && dropped.text === 'ArduPilot Ready' && dropped.sent === false,
      `ardupilot: before hearing a client only HEARTBEAT, no STATUSTEXT (log: "${dropped && dropped.text}" sent=${dropped && dropped.sent})`);
    cl.startHeartbeat();

    for (const [id, us] of [[ID.SYS_STATUS, 100000], [ID.EKF_STATUS_REPORT, 100000], [ID.LOCAL_POSITION_NED, 100000], [ID.EXTENDED_SYS_STATE, 100000], [ID.DISTANCE_SENSOR, 100000]]) {
      const res = await cl.interval(id, us);
      if (res !== 0) throw new CheckFailed(`ardupilot: SET_MESSAGE_INTERVAL ${id} -> ${res}`);
    }
    let nt = cl.texts.length;
    let res = await cl.interval(ID.ALTITUDE, 100000);
    let txt = await cl.waitText(/^No ap_message for mavlink id \(141\)$/, 1000, nt);
    check(res === 2 && txt, `ardupilot: ALTITUDE (141) denied: ACK ${res} + STATUSTEXT "${txt && txt.text}"`);

    nt = cl.texts.length;
    res = await cl.arm(true);
    txt = await cl.waitText(/^Arm: Need Position Estimate$/, 1000, nt);
    check(res === 4 && txt && txt.severity === 2, `ardupilot: arm before ready -> ACK ${res} (FAILED) + STATUSTEXT sev ${txt && txt.severity} "${txt && txt.text}"`);
    nt = cl.texts.length;
    res = await cl.setMode(4);
    txt = await cl.waitText(/^Mode change to GUIDED failed: requires position$/, 1000, nt);
    const res2 = await cl.setModeMsg(4);
    check(res === 4 && res2 === 4 && txt, `ardupilot: GUIDED before ready refused: DO_SET_MODE ${res}, SET_MODE (ack 11) ${res2}, "${txt && txt.text}"`);

    const pre = await waitUntil(() => cl.sys && (cl.sys.onboardControlSensorsHealth & PREARM_BIT) && cl.sys, 3000);
    const ekfAtPre = cl.ekf;
    check(pre && (pre.onboardControlSensorsPresent & PREARM_BIT) && (pre.onboardControlSensorsEnabled & PREARM_BIT)
      && ekfAtPre && ekfAtPre.flags === 0x07 && cl.count(32) === 0,
      `ardupilot: SYS_STATUS bit 28 healthy (present/enabled too) while EKF flags still ${hex(ekfAtPre && ekfAtPre.flags)} and no LOCAL_POSITION_NED yet`);
    nt = cl.texts.length;
    res = await cl.arm(true);
    txt = await cl.waitText(/^Arm: Need Position Estimate$/, 1000, nt);
    check(res === 4 && txt, `ardupilot: pre-arm healthy but no position: arm still refused (ACK ${res}, "${txt && txt.text}")`);
    const ekfReady = await waitUntil(() => cl.ekf && cl.ekf.flags === 0x33f && cl.ekf, 3000);
    const gap = ekfReady && (ekfReady.t - pre.t) / 1000;
    check(ekfReady && gap > 0.9 && gap < 1.8, `ardupilot: EKF flags 0x33f ${gap && gap.toFixed(2)} s after the pre-arm bit (expected ${(0.45 * READY).toFixed(2)} s)`);
    txt = await cl.waitText(/^EKF3 IMU0 is using GPS$/, 1000);
    const lp = await waitUntil(() => cl.lpos, 500);
    await fake.waitEvent('ready', e => e.what === 'position');
    const rdy = fake.events('ready');
    const started = fake.events('started')[0];
    check(txt && lp && rdy.length === 2 && rdy[0].what === 'prearm' && rdy[1].what === 'position'
      && Math.abs(rdy[0].t - started.t - 0.55 * READY) < 0.1 && Math.abs(rdy[1].t - started.t - READY) < 0.1,
      `ardupilot: "EKF3 IMU0 is using GPS", LOCAL_POSITION_NED once ready; ready events at ${rdy.map(e => `${e.what} ${(e.t - started.t).toFixed(2)} s`).join(', ')}`);

    res = await cl.arm(true);
    check(res === 2, `ardupilot: arm outside GUIDED refused (ACK result ${res})`);
    res = await cl.setModeMsg(4);
    check(res === 0, 'ardupilot: SET_MODE GUIDED acknowledged (COMMAND_ACK command 11, result 0)');
    res = await cl.setMode(4);
    check(res === 0, 'ardupilot: DO_SET_MODE GUIDED accepted');
    hb = await waitUntil(() => cl.hb && cl.hb.customMode === 4 && cl.hb, 1500);
    check(hb, 'ardupilot: heartbeat custom_mode GUIDED(4)');

    res = await cl.arm(true);
    check(res === 0, `ardupilot: arm in GUIDED accepted (ACK result ${res})`);
    const to = new common.NavTakeoffCommand(); to._param7 = 1.5;
    res = await cl.command(to);
    check(res === 0, `ardupilot: NAV_TAKEOFF 1.5 m accepted (ACK result ${res})`);
    const sawTakeoff = await waitUntil(() => cl.landed === 3, 1000);
    check(sawTakeoff, 'ardupilot: EXTENDED_SYS_STATE landed_state TAKEOFF(3) while climbing');
    const up = await waitUntil(() => cl.lpos && cl.lpos.z <= -1.45 && cl.lpos, 4000);
    check(up, `ardupilot: reached LOCAL_POSITION_NED z ${up ? up.z.toFixed(2) : '?'} m`);
    check(await waitUntil(() => cl.landed === 2, 500), 'ardupilot: landed_state IN_AIR(2) after take-off');
    res = await cl.arm(false);
    check(res === 4 && armedHb(await cl.nextHeartbeat()), `ardupilot: disarm in the air refused (ACK ${res}), still armed`);

    await sleep(100);
    const x0 = cl.lpos.x;
    cl.startStream(1, 0, 0);
    await sleep(1500);
    cl.stopStream();
    await sleep(150);
    const dx = cl.lpos.x - x0;
    check(dx > 1.0 && dx < 2.0 && Math.abs(cl.lpos.y) < 0.05 && Math.abs(cl.lpos.z + 1.5) < 0.05,
      `ardupilot: forward 1 m/s (frame 8) for 1.5 s moved x by ${dx.toFixed(2)} m`);

    const land = new common.NavLandCommand();
    res = await cl.command(land);
    check(res === 0, 'ardupilot: NAV_LAND accepted');
    check(await waitUntil(() => cl.landed === 4, 1000), 'ardupilot: landed_state LANDING(4) while descending');
    hb = await waitUntil(() => cl.hb && cl.hb.customMode === 9 && cl.hb, 1500);
    check(hb, 'ardupilot: heartbeat mode LAND(9)');
    hb = await waitUntil(() => cl.hb && cl.hb.customMode === 9 && !armedHb(cl.hb) && cl.hb, 5000);
    check(hb && cl.dist.currentDistance === 0 && cl.landed === 1, 'ardupilot: landed and disarmed (distance 0 cm, landed_state 1)');
    const onGround = [await cl.setMode(4), await cl.arm(true), await cl.arm(false)];
    hb = await cl.nextHeartbeat();
    check(onGround.join() === '0,0,0' && !armedHb(hb), `ardupilot: on the ground GUIDED, arm, disarm all accepted (${onGround.join()}), disarmed`);
    check(!cl.ekfFlagsSeen.has(0x33f | 0x80) && [...cl.ekfFlagsSeen].every(f => f === 0x07 || f === 0x33f),
      `ardupilot: EKF flags seen: ${[...cl.ekfFlagsSeen].map(hex).join(', ')} (never const_pos_mode)`);
  } finally {
    cl.close();
  }
  await stopFake(fake, 'ardupilot');
}

async function faultScenario() {
  const port = await freePort();
  const logFile = path.join(os.tmpdir(), `fake_autopilot_selftest_${process.pid}.jsonl`);
  const fake = spawnFake(['--profile', 'px4', '--listen', String(port), '--deny-arm', '1', '--ready-after-s', '0',
    '--takeover-after-s', '1', '--silent-after-s', '2', '--log', logFile, '--rate-hz', '25']);
  const cl = new Client(port);
  await cl.bind();
  try {
    await sleep(150); // let the fake bind
    cl.startHeartbeat();
    let hb = await cl.nextHeartbeat(3000);
    check(hb.autopilot === 12, 'faults: --listen answers the client (heartbeat)');
    let res = await cl.interval(ID.LOCAL_POSITION_NED, 0);
    await sleep(500);
    const r25 = cl.count(32) / 0.5;
    check(res === 0 && r25 >= 20 && r25 <= 30, `faults: interval 0 = --rate-hz 25 (${r25.toFixed(0)} Hz)`);

    cl.startStream(0, 0, -0.5);
    await sleep(600);
    res = await cl.setMode(6);
    check(res === 0, 'faults: OFFBOARD accepted after 0.6 s of 10 Hz setpoints');
    const tOffboard = Date.now();
    res = await cl.arm(true);
    check(res === 1, `faults: --deny-arm 1: first arm refused (ACK result ${res})`);
    res = await cl.arm(true);
    check(res === 0, `faults: second arm accepted (ACK result ${res})`);

    hb = await waitUntil(() => cl.hb && cl.hb.t > tOffboard + 900 && px4Main(cl.hb) === 3 && cl.hb, 2500);
    check(hb, `faults: --takeover-after-s 1: heartbeat POSCTL after ${((Date.now() - tOffboard) / 1000).toFixed(2)} s while setpoints still stream`);
    check(readLog(logFile).some(l => l.event === 'takeover'), 'faults: log has a takeover event');
    res = await cl.setMode(6);
    check(res !== 0, `faults: OFFBOARD refused after pilot takeover (ACK result ${res})`);

    const silent = await waitUntil(() => readLog(logFile).find(l => l.event === 'silent'), 3000, 50);
    check(silent, `faults: --silent-after-s 2: silent event at t=${silent && silent.t}`);
    await sleep(200);
    const n = cl.datagrams;
    await sleep(1300);
    const states = readLog(logFile).filter(l => l.kind === 'state');
    check(cl.datagrams === n && states.length && states[states.length - 1].silent === true,
      'faults: nothing received for 1.3 s after going silent, state log goes on with silent=true');
  } finally {
    cl.close();
  }
  await stopFake(fake, 'faults');
  fs.rmSync(logFile, { force: true });
}

async function signingScenario() {
  const port = await freePort();
  const key = MavLinkPacketSignature.key('swarmsweep test'); // node-mavlink: SHA-256 of the passphrase
  const fake = spawnFake(['--profile', 'px4', '--listen', String(port), '--signing-key', 'swarmsweep test', '--ready-after-s', '0']);
  const good = new Client(port, { key, verifyKey: key });
  const bad = new Client(port, { key: MavLinkPacketSignature.key('another key') });
  await good.bind();
  await bad.bind();
  try {
    await sleep(150); // let the fake bind
    good.startHeartbeat();
    let hb = await good.nextHeartbeat(3000);
    check(hb.autopilot === 12 && good.sig.ok > 0 && good.sig.bad === 0 && good.sig.unsigned === 0,
      'signing: the fake answers a signed client with signed frames that node-mavlink signature.matches(key) accepts');
    let res = await good.interval(ID.ATTITUDE, 20000);
    check(res === 0, `signing: signed SET_MESSAGE_INTERVAL accepted (ACK ${res})`);
    bad.startHeartbeat();
    good.startStream(0, 0, -0.5);
    await sleep(600);
    res = await good.setMode(6);
    check(res === 0, `signing: OFFBOARD accepted for the signed client (ACK result ${res})`);
    res = await good.arm(true);
    check(res === 0, `signing: arm accepted for the signed client (ACK result ${res})`);
    const armFrame = good.sent[common.CommandLong.MSG_ID];

    const nAcks = good.acks.length;
    const land = new common.NavLandCommand(); land.targetSystem = 1; land.targetComponent = 1;
    await bad.tx(land);                                    // another key
    const sm = new common.DoSetModeCommand(); sm.mode = 1; sm.customMode = 3; sm.targetSystem = 1; sm.targetComponent = 1;
    await bad.tx(sm);
    await good.tx(land, good.proto, null);                 // unsigned
    good.sock.send(armFrame, port, '127.0.0.1');           // replay of a good frame (same timestamp)
    await sleep(1200);
    bad.close();
    await sleep(300);
    hb = good.hb;
    check(bad.acks.length === 0 && bad.datagrams === 0 && good.acks.length === nAcks && px4Main(hb) === 6 && armedHb(hb),
      'signing: other key / unsigned / replayed commands get no COMMAND_ACK (still OFFBOARD, armed; nothing sent to the other-key client)');
    const evs = fake.events('bad_signature');
    const spaced = evs.every((e, i) => i === 0 || (e.t - evs[i - 1].t >= 0.99 && e.count > evs[i - 1].count));
    check(evs.length >= 2 && spaced, `signing: log has bad_signature events at most 1/s (${evs.map(e => `t=${e.t} count=${e.count}`).join(', ')})`);
    const st = fake.lines.filter(l => l.kind === 'state').pop();
    check(st && st.bad_signatures === bad.txCount + 2 && evs[evs.length - 1].count === st.bad_signatures,
      `signing: state bad_signatures=${st && st.bad_signatures} = ${bad.txCount} other-key frames + 1 unsigned + 1 replay`);
    check(good.sig.ok > 50 && good.sig.bad === 0 && good.sig.unsigned === 0 && good.sig.nonIncreasing === 0
      && good.sig.linkIds.size === 1 && good.sig.linkIds.has(0),
      `signing: ${good.sig.ok} frames from the fake all signed, link id 0, timestamps strictly increasing`);
  } finally {
    good.close();
    bad.close();
  }
  await stopFake(fake, 'signing');

  // key text: exactly 64 hex digits are the key itself; anything else (here 63 hex digits) is hashed
  const hexKey = crypto.randomBytes(32).toString('hex');
  for (const [text, k, what] of [[hexKey, Buffer.from(hexKey, 'hex'), '64 hex digits = raw key'],
    [hexKey.slice(1), crypto.createHash('sha256').update(hexKey.slice(1)).digest(), '63 hex digits = SHA-256 of the text']]) {
    const cl = new Client(null, { key: k, verifyKey: k });
    const p = await cl.bind();
    const f = spawnFake(['--profile', 'px4', '--connect', `127.0.0.1:${p}`, '--signing-key', text, '--ready-after-s', '0']);
    try {
      cl.startHeartbeat();
      await cl.nextHeartbeat(3000);
      const r = await cl.arm(true);
      check(cl.sig.ok > 0 && cl.sig.bad === 0 && r === 0, `signing: --signing-key ${what} (heartbeat verifies, arm acked ${r})`);
    } finally {
      cl.close();
    }
    await stopFake(f, 'signing key text');
  }
}

// ArduPilot SITL style TCP server: the clock starts with the first client; frames split across TCP
// writes; streams forgotten after --stop-streams-after-s; a second client replaces the first.
async function tcpScenario() {
  const port = await freePort('tcp');
  const fake = spawnFake(['--profile', 'ardupilot', '--tcp-listen', String(port), '--ready-after-s', '1', '--stop-streams-after-s', '1']);
  const a = new Client(port, { tcp: true });
  const b = new Client(port, { tcp: true });
  try {
    await sleep(1300); // longer than --ready-after-s, but no client yet
    check(fake.exitCode === null && fake.events('started').length === 0 && fake.events('ready').length === 0,
      'tcp: no client for 1.3 s -> the vehicle clock has not started (no started/ready events)');
    await a.connect();
    a.startHeartbeat();
    const hb = await a.nextHeartbeat(1500);
    check(hb.autopilot === 3 && fake.events('started')[0].trigger === 'tcp_client', 'tcp: heartbeat over TCP, clock started by the first client');

    // one COMMAND_LONG in two TCP writes, then the end of one frame and a whole one in the same write
    const c1 = new common.SetMessageIntervalCommand(); c1.messageId = ID.ATTITUDE; c1.interval = 50000; c1.targetSystem = 1; c1.targetComponent = 1;
    const f1 = a.frame(c1);
    let n = a.acks.length;
    a.write(f1.subarray(0, 7));
    await sleep(150);
    a.write(f1.subarray(7));
    let res = await a.waitAck(511, n);
    const c2 = new common.SetMessageIntervalCommand(); c2.messageId = ID.SYS_STATUS; c2.interval = 100000; c2.targetSystem = 1; c2.targetComponent = 1;
    const c3 = new common.SetMessageIntervalCommand(); c3.messageId = ID.EXTENDED_SYS_STATE; c3.interval = 100000; c3.targetSystem = 1; c3.targetComponent = 1;
    const f2 = a.frame(c2), f3 = a.frame(c3);
    const both = Buffer.concat([f2, f3]);
    n = a.acks.length;
    a.write(both.subarray(0, f2.length - 3));
    await sleep(100);
    a.write(both.subarray(f2.length - 3));
    const acks2 = await waitUntil(() => a.acks.slice(n).filter(x => x.command === 511).length === 2 && a.acks.slice(n), 1500);
    check(res === 0 && acks2 && acks2.every(x => x.result === 0), 'tcp: frames split across TCP writes (7 + rest; 2 frames cut 3 bytes before the first one\'s end) all acked 0');

    let nt = a.texts.length;
    res = await a.arm(true);
    const txt = await a.waitText(/^Arm: Need Position Estimate$/, 1000, nt);
    check(res === 4 && txt, `tcp: arm right after connecting refused (ACK ${res}, "${txt && txt.text}"): readiness counts from the first client`);
    await waitUntil(() => fake.events('ready').length === 2, 2000);
    res = await a.setMode(4);
    const armRes = await a.arm(true);
    const t1 = Date.now();
    const r20 = rateOf(a, 30, t1 - 700, t1);
    check(res === 0 && armRes === 0 && r20 >= 16 && r20 <= 24, `tcp: once ready GUIDED ${res}, arm ${armRes}; ATTITUDE at ${r20.toFixed(0)}/20 Hz`);

    const stopped = await waitUntil(() => fake.events('streams_stopped')[0], 2500);
    await sleep(150);
    const tS = Date.now();
    await sleep(1100); // at least one heartbeat: the link is up, only the streams are gone
    const since = Object.keys(a.arrivals).filter(id => a.count(+id, tS) > 0).join();
    check(stopped && stopped.msgids.join() === '1,30,245' && since === '0',
      `tcp: --stop-streams-after-s 1: streams ${stopped && stopped.msgids.join()} forgotten ${stopped && (stopped.t - fake.events('armed')[0].t).toFixed(2)} s after arming; since then only msgids ${since}`);
    res = await a.interval(ID.ATTITUDE, 50000);
    const back = await waitUntil(() => a.count(30, Date.now() - 300) >= 3, 1000);
    check(res === 0 && back, 'tcp: ATTITUDE back after asking again');

    await b.connect();
    const hbB = await b.nextHeartbeat(1500);
    const aClosed = await waitUntil(() => a.closed, 1000);
    res = await b.interval(ID.SYS_STATUS, 100000);
    nt = b.texts.length;
    const tB = Date.now();
    await sleep(400);
    const cl = fake.events('client');
    check(hbB && aClosed && res === 0 && b.count(30, tB) >= 5 && b.count(1, tB) >= 2 && cl.length === 2 && cl[1].replaced === true,
      'tcp: a second client replaces the first (first closed, second gets heartbeat, ACK, and the running ATTITUDE stream)');
  } finally {
    a.close();
    b.close();
  }
  await stopFake(fake, 'tcp');
}

async function prearmFailScenario() {
  {
    const cl = new Client();
    const port = await cl.bind();
    const TEXT = 'Preflight Fail: Compass Sensor 0 missing';
    const fake = spawnFake(['--profile', 'px4', '--connect', `127.0.0.1:${port}`, '--ready-after-s', '0.5', '--prearm-fail', TEXT]);
    try {
      cl.startHeartbeat();
      await cl.nextHeartbeat(3000);
      await cl.interval(ID.SYS_STATUS, 50000);
      cl.startStream(0, 0, 0);
      await sleep(1000);
      const sys = (cl.arrivals[1] || []).length;
      const nt = cl.texts.length;
      let res = await cl.arm(true);
      const txt = await cl.waitText(/^Preflight Fail: Compass Sensor 0 missing$/, 1000, nt);
      check(res === 1 && txt && cl.sys && !(cl.sys.onboardControlSensorsHealth & PREARM_BIT) && sys >= 15
        && fake.events('ready').map(e => e.what).join() === 'position',
        `prearm-fail px4: arm refused (ACK ${res}, "${txt && txt.text}"), bit 28 never healthy in ${sys} SYS_STATUS, only the position gets ready`);
      res = await cl.setMode(6);
      check(res === 0, `prearm-fail px4: OFFBOARD follows the normal readiness rule (ACK ${res})`);
    } finally {
      cl.close();
    }
    await stopFake(fake, 'prearm-fail px4');
  }
  {
    const cl = new Client();
    const port = await cl.bind();
    const TEXT = 'Compass not calibrated; check COMPASS_OFS_X and friends'; // "PreArm: " + this > 50 chars: chunked
    const fake = spawnFake(['--profile', 'ardupilot', '--connect', `127.0.0.1:${port}`, '--ready-after-s', '1', '--prearm-fail', TEXT]);
    try {
      const hb = await cl.nextHeartbeat(3000);
      cl.startHeartbeat();
      const want = new RegExp(`^PreArm: ${TEXT}$`);
      const first = await cl.waitText(want, 1500);
      check(first && first.chunks === 2 && first.severity === 2 && Math.abs((first.t - hb.t) / 1000 - 0.55) < 0.3,
        `prearm-fail ardupilot: unasked "${first && first.text}" (${first && first.chunks} STATUSTEXT chunks, sev ${first && first.severity}) at the pre-arm time`);
      await cl.interval(ID.SYS_STATUS, 50000);
      await waitUntil(() => fake.events('ready').length === 1, 1500);
      let res = await cl.setMode(4);
      check(res === 0, `prearm-fail ardupilot: GUIDED once the position is ready (ACK ${res})`);
      const nt = cl.texts.length;
      res = await cl.arm(true);
      const txt = await cl.waitText(want, 1000, nt);
      check(res === 4 && txt && cl.sys && !(cl.sys.onboardControlSensorsHealth & PREARM_BIT) && (cl.sys.onboardControlSensorsPresent & PREARM_BIT),
        `prearm-fail ardupilot: arm in GUIDED refused (ACK ${res}, "PreArm: ..."), bit 28 present but never healthy`);
    } finally {
      cl.close();
    }
    await stopFake(fake, 'prearm-fail ardupilot');
  }
}

async function main() {
  // 42 s alone; ctest, beside the heavy scenarios, gives it longer (FAKE_SELFTEST_DEADLINE_S).
  const deadlineS = Number(process.env.FAKE_SELFTEST_DEADLINE_S || 60);
  const deadline = setTimeout(() => fail(`self-test took longer than ${deadlineS} s`), deadlineS * 1000);
  deadline.unref();
  await cliChecks();
  await px4Scenario();
  await ardupilotScenario();
  await faultScenario();
  await signingScenario();
  await tcpScenario();
  await prearmFailScenario();
  console.log(`${passed} passed, 0 failed (${((Date.now() - T0) / 1000).toFixed(1)} s)`);
  process.exit(0);
}

function fail(reason) {
  for (const c of children) { try { c.kill('SIGKILL'); } catch (_) { /* gone */ } }
  console.log(`FAIL: ${reason}`);
  console.log(`${passed} passed, 1 failed`);
  process.exit(1);
}

main().catch(e => fail(e instanceof CheckFailed ? e.message : (e && e.stack ? e.stack.split('\n')[0] : String(e))));
