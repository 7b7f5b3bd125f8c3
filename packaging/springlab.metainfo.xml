<?xml version="1.0" encoding="UTF-8"?>
<!-- AppStream metadata for software centres; install as share/metainfo/springlab.metainfo.xml. -->
<component type="desktop-application">
  <id>springlab</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>MIT</project_license>
  <name>SpringLab</name>
  <summary>Explore spring-mass vibrations, resonance and the phase plane</summary>
  <description>
    <p>
      SpringLab is an instrument for the mass on a spring: change the mass, the spring
      constant, the damping and the driving force and watch the motion change at once,
      in time and in the phase plane with its direction field. Click in the phase plane
      to seed trajectories, find resonance, compare Euler, Euler-Cromer and Runge-Kutta.
    </p>
    <p>
      Sessions save everything to a small JSON file; figures export as PNG at slide size
      or SVG, and the trajectories as CSV. Made for teachers at a projector and students
      working alone.
    </p>
  </description>
  <launchable type="desktop-id">springlab.desktop</launchable>
  <provides>
    <binary>springlab</binary>
    <mediatype>application/x-springlab-session+json</mediatype>
  </provides>
  <categories>
    <category>Education</category>
    <category>Science</category>
    <category>Physics</category>
  </categories>
  <keywords>
    <keyword>oscillator</keyword>
    <keyword>resonance</keyword>
    <keyword>phase plane</keyword>
  </keywords>
  <content_rating type="oars-1.1"/>
  <releases>
    <release version="0.1.0" date="2026-12-13"/>
  </releases>
</component>
