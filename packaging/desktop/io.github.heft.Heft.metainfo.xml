<?xml version="1.0" encoding="UTF-8"?>
<component type="desktop-application">
  <id>io.github.heft.Heft</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>LicenseRef-proprietary</project_license>
  <name>Heft</name>
  <summary>Teach a robot to recognise objects by manipulating them</summary>
  <description>
    <p>
      Heft runs supervised learning sessions in which a robot arm holds an object and moves it
      before a stereo camera. Stereo SIFT features are triangulated, tracked as long-term 3D
      trajectories, separated from the arm's own features and from background motion, and stored
      in an object feature database that recognises the objects in clutter.
    </p>
    <p>
      It ships a simulated stereo rig with an arm, so every experiment runs without hardware:
      the evaluation of Sushkov and Sammut (2011), Tables 1 to 3 and Figure 8, is reproducible with
      the heft command.
    </p>
  </description>
  <launchable type="desktop-id">io.github.heft.Heft.desktop</launchable>
  <provides>
    <binary>heft</binary>
  </provides>
  <categories>
    <category>Science</category>
    <category>Robotics</category>
  </categories>
  <content_rating type="oars-1.1"/>
  <releases>
    <release version="@PROJECT_VERSION@" date="2026-12-14"/>
  </releases>
</component>
