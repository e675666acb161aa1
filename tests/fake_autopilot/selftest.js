#!/usr/bin/env node
'use strict';
// Self-test of fake_autopilot.js: plays a simple offboard client with node-mavlink against the fake
// (spawned as a child process). One line per check; exit 0 when all pass, 1 on the first failure.

const crypto = require('crypto');
const dgram = require('dgram');
const fs = require('fs');
const os = require('os');
const path = require('path');
const { spawn, spawnSync } = require('child_process');
const { Writable } = require('stream');
const {
  MavLinkPacketSplitter, MavLinkPacketParser, MavLinkProtocolV2, MavLinkPacketSignature, minimal, common,
} = require('node-mavlink');

const FAKE = path.join(__dirname, 'fake_autopilot.js');
const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY };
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
// key: sign everything sent (node-mavlink's sign(), link id 1, millisecond timestamps kept strictly
// increasing); verifyKey: accept only frames whose signature node-mavlink's matches(verifyKey) accepts.
class Client {
  constructor(fakePort = null, { key = null, verifyKey = null } = {}) {
    this.sock = dgram.createSocket('udp4');
    this.peer = fakePort ? { address: '127.0.0.1', port: fakePort } : null;
    this.proto = new MavLinkProtocolV2(255, 190);
    this.signedProto = new MavLinkProtocolV2(255, 190, MavLinkProtocolV2.IFLAG_SIGNED);
    this.key = key; this.verifyKey = verifyKey;
    this.seq = 0; this.lastSignMs = 0; this.txCount = 0;
    this.sent = {};                     // msgid -> last frame sent
    this.sig = { ok: 0, bad: 0, unsigned: 0, lastTs: -1, nonIncreasing: 0, linkIds: new Set() };
    this.datagrams = 0;
    this.hb = null; this.hbCount = 0;
    this.dist = null; this.lpos = null; this.alt = null; this.landed = null;
    this.acks = [];
    this.stream = null;
    const parser = new MavLinkPacketParser();
    parser.on('data', p => this.onPacket(p));
    this.sock.on('message', (buf, rinfo) => {
      this.datagrams++;
      if (!this.peer) this.peer = { address: rinfo.address, port: rinfo.port };
      const splitter = new MavLinkPacketSplitter(); // one per datagram
      splitter.on('data', chunk => parser.write(chunk));
      splitter.end(buf);
    });
    const self = this;
    this.out = new Writable({
      write(chunk, _e, cb) { if (self.peer) self.sock.send(chunk, self.peer.port, self.peer.address, () => {}); cb(); },
    });
  }

  bind() { return new Promise(res => this.sock.bind(0, '127.0.0.1', () => res(this.sock.address().port))); }

  close() { this.stopStream(); clearInterval(this.hbTimer); try { this.sock.close(); } catch (_) { /* closed */ } }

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
    switch (p.header.msgid) {
      case minimal.Heartbeat.MSG_ID: this.hb = { ...m, t }; this.hbCount++; break;
      case common.DistanceSensor.MSG_ID: this.dist = m; break;
      case common.LocalPositionNed.MSG_ID: this.lpos = m; break;
      case common.Altitude.MSG_ID: this.alt = m; break;
      case common.ExtendedSysState.MSG_ID: this.landed = m.landedState; break;
      case common.CommandAck.MSG_ID: this.acks.push({ command: m.command, result: m.result, t }); break;
      default: break;
    }
  }

  tx(msg, proto = this.proto, key = this.key) {
    let b = (key ? this.signedProto : proto).serialize(msg, this.seq);
    this.seq = (this.seq + 1) & 255;
    if (key) {
      this.lastSignMs = Math.max(Date.now(), this.lastSignMs + 1);
      b = this.signedProto.sign(b, 1, key, this.lastSignMs);
    }
    this.sent[msg.constructor.MSG_ID] = b;
    this.txCount++;
    return new Promise(res => this.out.write(b, () => res(b.length)));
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

  async command(cmd, timeoutMs = 1500, key = this.key) {
    cmd.targetSystem = 1; cmd.targetComponent = 1;
    const n = this.acks.length;
    await this.tx(cmd, this.proto, key);
    const a = await waitUntil(() => this.acks.slice(n).find(x => x.command === cmd.command), timeoutMs);
    if (!a) throw new CheckFailed(`no COMMAND_ACK for command ${cmd.command} within ${timeoutMs} ms`);
    return a.result;
  }

  setMode(custom) { const c = new common.DoSetModeCommand(); c.mode = 1; c.customMode = custom; return this.command(c); }
  arm(on = true, key = this.key) { const c = new common.ComponentArmDisarmCommand(); c.arm = on ? 1 : 0; return this.command(c, 1500, key); }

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

function freeUdpPort() {
  return new Promise(res => {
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

// ------------------------------------------------------------------ scenarios
async function cliChecks() {
  const bad = spawnSync(process.execPath, [FAKE, '--profile', 'inav', '--listen', '14540'], { encoding: 'utf8', timeout: 5000 });
  check(bad.status === 2 && bad.stderr.trim().split('\n').length === 1, `cli: bad --profile -> exit 2 with one line (${bad.stderr.trim()})`);
  const none = spawnSync(process.execPath, [FAKE, '--profile', 'px4'], { encoding: 'utf8', timeout: 5000 });
  check(none.status === 2, 'cli: missing --connect/--listen -> exit 2');
  const help = spawnSync(process.execPath, [FAKE, '--help'], { encoding: 'utf8', timeout: 5000 });
  check(help.status === 0 && /--profile/.test(help.stdout), 'cli: --help prints usage, exit 0');
}

async function px4Scenario() {
  const cl = new Client();
  const port = await cl.bind();
  const fake = spawnFake(['--profile', 'px4', '--connect', `127.0.0.1:${port}`]);
  try {
    cl.startHeartbeat();
    let hb = await cl.nextHeartbeat(3000);
    check(hb.autopilot === 12 && hb.type === 2 && px4Main(hb) === 3 && !armedHb(hb) && hb.systemStatus === 3,
      `px4: heartbeat autopilot=12 type=2 main mode POSCTL(3), disarmed (custom_mode=0x${hb.customMode.toString(16)})`);

    // things to ignore: unknown message id, garbage, another system's traffic, commands for another system
    for (const b of junkFrames()) cl.sock.send(b, cl.peer.port, cl.peer.address);
    const other = new MavLinkProtocolV2(7, 1);
    const hb7 = new minimal.Heartbeat(); hb7.type = 2; hb7.autopilot = 12; hb7.mavlinkVersion = 3;
    await cl.tx(hb7, other);
    const armOther = new common.ComponentArmDisarmCommand(); armOther.arm = 1; armOther.targetSystem = 7;
    const nAcks = cl.acks.length;
    await cl.tx(armOther);
    await sleep(400);
    hb = await cl.nextHeartbeat();
    check(cl.acks.length === nAcks && !armedHb(hb) && fake.exitCode === null,
      'px4: ignores unknown msg id, garbage, other systems and commands for sysid 7 (no ACK, still alive)');

    let res = await cl.setMode(6);
    check(res === 1 || res === 2, `px4: OFFBOARD before any setpoint refused (ACK result ${res})`);
    hb = await cl.nextHeartbeat();
    check(px4Main(hb) === 3, 'px4: heartbeat still POSCTL after the refusal');

    cl.startStream(0, 0, -0.5);
    await sleep(1500);
    res = await cl.setMode(6);
    check(res === 0, `px4: OFFBOARD after 1.5 s of 10 Hz setpoints accepted (ACK result ${res})`);
    hb = await waitUntil(() => cl.hb && px4Main(cl.hb) === 6 && cl.hb, 1500);
    check(hb, 'px4: heartbeat main mode OFFBOARD(6)');

    res = await cl.arm(true, crypto.randomBytes(32)); // no --signing-key: signed frames are taken unchecked
    check(res === 0, `px4: arm (signed with some random key, fake has no key) accepted (ACK result ${res})`);
    hb = await waitUntil(() => cl.hb && armedHb(cl.hb) && cl.hb, 1500);
    check(hb && hb.systemStatus === 4, 'px4: heartbeat armed (base_mode 0x80), system_status ACTIVE');

    const t0 = Date.now();
    const d = await waitUntil(() => cl.dist && cl.dist.currentDistance >= 150 && cl.dist, 8000);
    check(d && d.orientation === 25 && d.maxDistance === 4000,
      `px4: climbed to DISTANCE_SENSOR ${d ? d.currentDistance : '?'} cm in ${((Date.now() - t0) / 1000).toFixed(1)} s`);
    check(cl.lpos && cl.lpos.z < -1.4 && Math.abs(cl.lpos.vz + 0.5) < 0.05 && cl.landed === 2,
      `px4: LOCAL_POSITION_NED z=${cl.lpos && cl.lpos.z.toFixed(2)} vz=${cl.lpos && cl.lpos.vz.toFixed(2)}, landed_state=${cl.landed}`);

    cl.stopStream();
    const tStop = Date.now();
    hb = await waitUntil(() => cl.hb && cl.hb.t > tStop && px4Main(cl.hb) !== 6 && cl.hb, 2500);
    const dt = (Date.now() - tStop) / 1000;
    check(hb && px4Main(hb) === 3 && dt <= 1.7,
      `px4: setpoint stream stopped -> heartbeat back to POSCTL after ${dt.toFixed(2)} s (0.5 s loss + <= 1 s heartbeat period)`);
    const lost = fake.lines.find(l => l.kind === 'event' && l.event === 'offboard_lost');
    check(lost, 'px4: log has an offboard_lost event');
    await sleep(200);
    check(Math.abs(cl.lpos.vz) < 1e-6 && cl.lpos.z < -1.4, 'px4: holds position in POSCTL (vz 0)');
    const st = fake.lines.filter(l => l.kind === 'state').pop();
    check(st && st.mode === 'POSCTL' && st.armed === true && st.setpoints > 40 && typeof st.yaw_rate === 'number',
      `px4: state log line ${JSON.stringify(st)}`);
  } finally {
    cl.close();
  }
  await stopFake(fake, 'px4');
}

async function ardupilotScenario() {
  const cl = new Client();
  const port = await cl.bind();
  const fake = spawnFake(['--profile', 'ardupilot', '--connect', `127.0.0.1:${port}`]);
  try {
    cl.startHeartbeat();
    let hb = await cl.nextHeartbeat(3000);
    check(hb.autopilot === 3 && hb.type === 2 && hb.customMode === 0 && !armedHb(hb),
      'ardupilot: heartbeat autopilot=3 type=2 mode STABILIZE(0), disarmed');

    let res = await cl.arm(true);
    check(res === 2, `ardupilot: arm outside GUIDED refused (ACK result ${res})`);

    const sm = new common.SetMode(); sm.targetSystem = 1; sm.baseMode = 1; sm.customMode = 4;
    const n = cl.acks.length;
    await cl.tx(sm);
    const a = await waitUntil(() => cl.acks.slice(n).find(x => x.command === 11), 1500);
    check(a && a.result === 0, 'ardupilot: SET_MODE GUIDED acknowledged (COMMAND_ACK command 11, result 0)');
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
    const alt = await waitUntil(() => cl.alt && cl.alt.altitudeRelative >= 1.45 && cl.alt, 4000);
    check(alt, `ardupilot: reached ALTITUDE altitude_relative ${alt ? alt.altitudeRelative.toFixed(2) : '?'} m`);
    check(await waitUntil(() => cl.landed === 2, 500), 'ardupilot: landed_state IN_AIR(2) after take-off');

    await sleep(100);
    const x0 = cl.lpos.x;
    cl.startStream(1, 0, 0);
    await sleep(1500);
    cl.stopStream();
    await sleep(100);
    const dx = cl.lpos.x - x0;
    check(dx > 1.0 && dx < 2.0 && Math.abs(cl.lpos.y) < 0.05 && Math.abs(cl.lpos.z + 1.5) < 0.05,
      `ardupilot: forward 1 m/s (frame 8) for 1.5 s moved x by ${dx.toFixed(2)} m`);

    const land = new common.NavLandCommand();
    res = await cl.command(land);
    check(res === 0, 'ardupilot: NAV_LAND accepted');
    hb = await waitUntil(() => cl.hb && cl.hb.customMode === 9 && cl.hb, 1500);
    check(hb, 'ardupilot: heartbeat mode LAND(9)');
    hb = await waitUntil(() => cl.hb && cl.hb.customMode === 9 && !armedHb(cl.hb) && cl.hb, 5000);
    check(hb && cl.dist.currentDistance === 0 && cl.landed === 1, 'ardupilot: landed and disarmed (distance 0 cm, landed_state 1)');
  } finally {
    cl.close();
  }
  await stopFake(fake, 'ardupilot');
}

async function faultScenario() {
  const port = await freeUdpPort();
  const logFile = path.join(os.tmpdir(), `fake_autopilot_selftest_${process.pid}.jsonl`);
  const fake = spawnFake(['--profile', 'px4', '--listen', String(port), '--deny-arm', '1',
    '--takeover-after-s', '1', '--silent-after-s', '2', '--log', logFile, '--rate-hz', '25']);
  const cl = new Client(port);
  await cl.bind();
  try {
    await sleep(150); // let the fake bind
    cl.startHeartbeat();
    let hb = await cl.nextHeartbeat(3000);
    check(hb.autopilot === 12, 'faults: --listen answers the client (heartbeat)');

    cl.startStream(0, 0, -0.5);
    await sleep(600);
    let res = await cl.setMode(6);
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
  const port = await freeUdpPort();
  const key = MavLinkPacketSignature.key('swarmsweep test'); // node-mavlink: SHA-256 of the passphrase
  const fake = spawnFake(['--profile', 'px4', '--listen', String(port), '--signing-key', 'swarmsweep test']);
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
    bad.startHeartbeat();
    good.startStream(0, 0, -0.5);
    await sleep(600);
    let res = await good.setMode(6);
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
    const evs = fake.lines.filter(l => l.kind === 'event' && l.event === 'bad_signature');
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
  const hex = crypto.randomBytes(32).toString('hex');
  for (const [text, k, what] of [[hex, Buffer.from(hex, 'hex'), '64 hex digits = raw key'],
    [hex.slice(1), crypto.createHash('sha256').update(hex.slice(1)).digest(), '63 hex digits = SHA-256 of the text']]) {
    const cl = new Client(null, { key: k, verifyKey: k });
    const p = await cl.bind();
    const f = spawnFake(['--profile', 'px4', '--connect', `127.0.0.1:${p}`, '--signing-key', text]);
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

async function main() {
  const deadline = setTimeout(() => fail('self-test took longer than 60 s'), 60000);
  deadline.unref();
  await cliChecks();
  await px4Scenario();
  await ardupilotScenario();
  await faultScenario();
  await signingScenario();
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
