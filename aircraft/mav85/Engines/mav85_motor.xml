<?xml version="1.0"?>
<!-- ASSUMED: a 1104-class outrunner on a 2S battery (plausible catalogue values, not a measured motor). -->
<brushless_dc_motor name="mav85 motor">
  <velocityconstant> 3000 </velocityconstant>  <!-- Kv, RPM per volt -->
  <coilresistance unit="OHMS"> 0.25 </coilresistance>
  <noloadcurrent unit="AMPERES"> 0.3 </noloadcurrent>
  <maxvolts unit="VOLTS"> 7.4 </maxvolts>
</brushless_dc_motor>
