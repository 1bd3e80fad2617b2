# openapi-python-client settings for the phaseplan client
project_name_override: phaseplan-client
package_name_override: phaseplan_client
content_type_overrides:
  image/png: application/octet-stream
  image/svg+xml: application/octet-stream
  text/html: text/plain
