<?xml version="1.0" encoding="UTF-8"?>
<!-- shared-mime-info: SpringLab session files open in SpringLab from a file manager.
     Install as share/mime/packages/springlab.xml, then run update-mime-database share/mime. -->
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-springlab-session+json">
    <comment>SpringLab session</comment>
    <sub-class-of type="application/json"/>
    <generic-icon name="springlab"/>
    <glob pattern="*.springlab.json" weight="60"/>
  </mime-type>
</mime-info>
