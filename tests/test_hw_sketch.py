"""The Arduino sketch, compiled for this machine against a small Arduino/Wire stand-in whose I2C
bus holds an ICM-20948 (+ AK09916) and a BMP280 with the datasheet's worked example: its output
must parse with the host's LineParser and give the datasheet's pressure."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

import imukit.hw
from imukit.hw.protocol import LineParser

SKETCH = Path(imukit.hw.__file__).parent / "arduino" / "imukit_stream" / "imukit_stream.ino"

ARDUINO_H = r"""
#pragma once
#include <cstdint>
#include <cstdio>
#include <cstddef>
#define F(x) x
#define HEX 16
extern uint32_t fake_now_us;
inline uint32_t micros() { return fake_now_us; }
inline void delay(unsigned long ms) { fake_now_us += ms * 1000UL; }
struct Print {
  virtual size_t write(uint8_t c) = 0;
  virtual ~Print() {}
  size_t print(const char *s) { size_t n = 0; while (*s) n += write((uint8_t)*s++); return n; }
  size_t print(char c) { return write((uint8_t)c); }
  size_t num(unsigned long long v, int base) { char b[40]; std::snprintf(b, 40, base == 16 ? "%llX" : "%llu", v); return print(b); }
  size_t print(unsigned int v, int base = 10) { return num(v, base); }
  size_t print(unsigned long v, int base = 10) { return num(v, base); }
  size_t print(int v, int base = 10) { if (base == 16) return num((unsigned)v, 16); char b[40]; std::snprintf(b, 40, "%d", v); return print(b); }
  size_t print(double v, int dec = 2) { char b[64]; std::snprintf(b, 64, "%.*f", dec, v); return print(b); }
  template <typename T> size_t println(T v) { size_t n = print(v); return n + print("\r\n"); }
  template <typename T> size_t println(T v, int k) { size_t n = print(v, k); return n + print("\r\n"); }
};
struct HardwareSerial : Print {
  void begin(unsigned long) {}
  int available() { return 0; }
  int read() { return -1; }
  size_t write(uint8_t c) override { std::putchar(c); return 1; }
};
extern HardwareSerial Serial;
"""

WIRE_H = r"""
#pragma once
#include <cstdint>
#include <cstring>
struct FakeDev { bool present = false; uint8_t regs[4][256] = {}; uint8_t bank = 0; bool banked = false; };
extern FakeDev fake_bus[128];
struct TwoWire {
  uint8_t addr = 0, reg = 0, n = 0, buf[32] = {}, pos = 0, len = 0;
  void begin() {}
  void setClock(uint32_t) {}
  void beginTransmission(uint8_t a) { addr = a; n = 0; }
  size_t write(uint8_t v) {
    FakeDev &d = fake_bus[addr];
    if (n == 0) reg = v;
    else if (d.banked && reg == 0x7F) d.bank = (v >> 4) & 3;
    else d.regs[d.bank][(uint8_t)(reg + n - 1)] = v;
    n++;
    return 1;
  }
  uint8_t endTransmission(bool stop = true) { (void)stop; return fake_bus[addr].present ? 0 : 2; }
  uint8_t requestFrom(uint8_t a, uint8_t count) {
    FakeDev &d = fake_bus[a];
    if (!d.present) return 0;
    for (uint8_t i = 0; i < count; i++) buf[i] = d.regs[d.bank][(uint8_t)(reg + i)];
    pos = 0; len = count;
    return count;
  }
  int read() { return pos < len ? buf[pos++] : -1; }
};
extern TwoWire Wire;
"""

MAIN = r"""
#include "Arduino.h"
#include "Wire.h"
uint32_t fake_now_us = 0;
HardwareSerial Serial;
FakeDev fake_bus[128];
TwoWire Wire;
#include "sketch.cpp"
static void put16be(uint8_t *r, int v) { r[0] = (uint8_t)((v >> 8) & 0xFF); r[1] = (uint8_t)(v & 0xFF); }
static void put16le(uint8_t *r, int v) { r[0] = (uint8_t)(v & 0xFF); r[1] = (uint8_t)((v >> 8) & 0xFF); }
int main() {
  FakeDev &icm = fake_bus[0x69]; icm.present = true; icm.banked = true;
  icm.regs[0][0x00] = 0xEA;
  put16be(&icm.regs[0][0x31], 8192);  // acc z: 1 g at ±4 g
  put16be(&icm.regs[0][0x33], 655);   // gyr x: 10 °/s at ±500 °/s
  FakeDev &ak = fake_bus[0x0C]; ak.present = true;
  ak.regs[0][0x00] = 0x48; ak.regs[0][0x01] = 0x09;
  put16le(&ak.regs[0][0x11], 100); put16le(&ak.regs[0][0x13], -200); put16le(&ak.regs[0][0x15], 300);
  FakeDev &bmp = fake_bus[0x76]; bmp.present = true;
  bmp.regs[0][0xD0] = 0x58;
  const int trim[12] = {27504, 26435, -1000, 36477, -10685, 3024, 2855, 140, -7, 15500, -14600, 6000};
  for (int i = 0; i < 12; i++) put16le(&bmp.regs[0][0x88 + 2 * i], trim[i]);
  const uint32_t adc_P = 415148, adc_T = 519888;
  bmp.regs[0][0xF7] = adc_P >> 12; bmp.regs[0][0xF8] = (adc_P >> 4) & 0xFF; bmp.regs[0][0xF9] = (adc_P & 0xF) << 4;
  bmp.regs[0][0xFA] = adc_T >> 12; bmp.regs[0][0xFB] = (adc_T >> 4) & 0xFF; bmp.regs[0][0xFC] = (adc_T & 0xF) << 4;
  setup();
  for (int i = 0; i < 6000; i++) { loop(); fake_now_us += 1000; }  // 6 s of loop() at 1 kHz
  return 0;
}
"""


@pytest.mark.slow
@pytest.mark.skipif(
    shutil.which("g++") is None, reason="needs g++ to compile the sketch for this machine"
)
def test_sketch_streams_the_line_protocol(tmp_path):
    (tmp_path / "Arduino.h").write_text(ARDUINO_H)
    (tmp_path / "Wire.h").write_text(WIRE_H)
    (tmp_path / "sketch.cpp").write_text('#include "Arduino.h"\n' + SKETCH.read_text())
    (tmp_path / "main.cpp").write_text(MAIN)
    exe = tmp_path / "sketch"
    subprocess.run(
        [
            "g++",
            "-std=c++17",
            "-Wall",
            "-Werror",
            "-Wno-unused-function",
            "-I",
            str(tmp_path),
            str(tmp_path / "main.cpp"),
            "-o",
            str(exe),
        ],
        check=True,
        capture_output=True,
    )
    out = subprocess.run([str(exe)], check=True, capture_output=True, timeout=30).stdout
    p = LineParser()
    samples = p.feed(out)
    p.finish()
    assert p.header.info == {"board": "icm20948+bmp280", "rate_hz": "100"}
    assert p.header.channels == ["acc", "gyr", "mag", "pressure", "temp"]
    assert p.stats.headers == 2  # at start and again after 5 s
    assert p.stats.bad_lines == 0 and p.stats.checksum_errors == 0 and p.stats.partial_lines == 0
    assert len(samples) == 600  # 6 s at 100 Hz
    t, v = samples[0]
    assert v["acc"] == pytest.approx((0.0, 0.0, 9.80665))
    assert v["gyr"][0] == pytest.approx(10 * 3.141592653589793 / 180, rel=1e-3)
    assert v["mag"] == pytest.approx(
        (15.0, 30.0, -45.0)
    )  # AK09916 y, z turned into the accelerometer's axes
    assert v["pressure"] == pytest.approx(
        100653.25, abs=0.005
    )  # 25767233 / 256, printed to 0.01 Pa
    assert v["temp"] == pytest.approx(21.0)
    assert samples[1][0] - t == pytest.approx(0.01)
